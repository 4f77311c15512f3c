"""Writing files so that a failure leaves nothing half-written: a temporary file beside the target, then a rename.

The temporary file is created with the mode the user's umask gives a new file (not the 0600 of ``mkstemp``), in
the real directory of the target (symbolic links resolved, so that the rename never crosses file systems).
"""

from __future__ import annotations

import contextlib
import os
import secrets


def _folder(path: str) -> str:
    folder = os.path.dirname(os.path.realpath(path))
    os.makedirs(folder, exist_ok=True)
    return folder


@contextlib.contextmanager
def temporary_beside(path):
    """A free temporary name in the real directory of `path` for a writer that wants a file name; renamed to
    `path` when the block ends without an exception, removed otherwise. Yields the temporary name."""
    path = os.fspath(path)
    folder = _folder(path)
    tmp = os.path.join(folder, f".tmp-{secrets.token_hex(6)}-{os.path.basename(path)}")
    try:
        yield tmp
        os.replace(tmp, os.path.join(folder, os.path.basename(path)))
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def atomic_write(path, write) -> str:
    """Call ``write(f)`` on a binary file object, then move the file to `path`; returns `path`."""
    path = os.fspath(path)
    folder = _folder(path)
    while True:
        tmp = os.path.join(folder, f".tmp-{secrets.token_hex(6)}-{os.path.basename(path)}")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # the umask applies, as for any new file
            break
        except FileExistsError:
            continue
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, os.path.join(folder, os.path.basename(path)))
    except BaseException:
        os.unlink(tmp)
        raise
    return path
