"""Write files so that a reader never sees a partial one.

Everything is written to a temporary name in the target directory and renamed
into place (``os.replace`` is atomic on POSIX within one file system).
"""
from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from hatchgen.errors import InputError

__all__ = ["atomic_write_bytes", "staging_dir", "check_writable_dir"]


def check_writable_dir(path: Path, *, what: str = "--out") -> Path:
    """Create ``path`` if needed and check it can be written; raise InputError if not."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{what}: cannot create directory '{path}' ({exc.strerror or exc})") from None
    if not path.is_dir():
        raise InputError(f"{what}: '{path}' is not a directory")
    if not os.access(path, os.W_OK | os.X_OK):
        raise InputError(f"{what}: directory '{path}' is not writable")
    return path


def atomic_write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


@contextlib.contextmanager
def staging_dir(parent: Path):
    """A temporary directory inside ``parent``, removed on exit.

    Write a multi-file result into it, then move the pieces into place with
    :func:`os.replace` (index file last) so a failure leaves nothing behind.
    """
    tmp = Path(tempfile.mkdtemp(prefix=".staging.", dir=parent))
    try:
        yield tmp
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
