"""The constructors of the built-in controllers, tasks, criteria and obstacles, one per kind of the C++ catalog.

They are made at import from the tables declared next to the C++ code (:mod:`nrplanar.catalog`): the keywords
are the C++ fields, with the C++ defaults, checked by the C++ table. ``help(nrplanar.LineTask)`` lists them with
their units; the type stub ``kinds.pyi`` is generated from the same tables (``nrplanar catalog --stub``).
"""

from . import catalog as _catalog

__all__ = [e.title for e in _catalog.ENTRIES if e.group in ("controller", "task", "criterion", "obstacle")]
globals().update({e.title: _catalog.factory(e) for e in _catalog.ENTRIES if e.title in __all__})
