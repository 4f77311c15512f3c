"""The arms of the paper's examples, as uniform arms (``Model.uniform`` keywords): the run files' ``preset``."""

from __future__ import annotations

EXAMPLES = {
    # the paper's Fig. 2 arm: five 0.4 m, 2 kg links, friction 0.1 N m s/rad, a 0.5 kg load
    "line5r": {"n": 5, "length": 0.4, "mass": 2.0, "friction": 0.1, "m_load": 0.5},
    # the paper's Fig. 3 arm: four 0.45 m, 1 kg links
    "path4r": {"n": 4, "length": 0.45, "mass": 1.0},
}


def example_arm(name: str):
    """The arm of one of the paper's examples: 'line5r' (Fig. 2: five 0.4 m, 2 kg rods, B = 0.1 N m s/rad, 0.5 kg
    load) or 'path4r' (Fig. 3: four 0.45 m, 1 kg rods)."""
    from ._nrplanar import Model

    if name not in EXAMPLES:
        raise ValueError(f"example_arm: got {name!r}; allowed values: {', '.join(EXAMPLES)}")
    return Model.uniform(**EXAMPLES[name])
