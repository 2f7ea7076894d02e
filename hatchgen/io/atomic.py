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


def check_writable_dir(path: Path, *, what: str = "path") -> Path:
    """Create ``path`` if needed and check it can be written; raise InputError if not."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{what}: cannot create directory '{path}' ({exc.strerror or exc})", key=what) from None
    if not path.is_dir():
        raise InputError(f"{what}: '{path}' is not a directory", key=what)
    if not os.access(path, os.W_OK | os.X_OK):
        raise InputError(f"{what}: directory '{path}' is not writable", key=what)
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


def _probe_writable(parent: Path) -> bool:
    """Really try to create a file in ``parent`` (``os.access`` says yes to root even on /proc)."""
    try:
        fd, tmp = tempfile.mkstemp(prefix=".probe.", dir=parent)
    except OSError:
        return False
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(tmp)
    return True


def check_output_file(path, *, what: str = "path", suffixes=(".png",), inputs=()) -> Path:
    """Check an output file path before any work is done; raise InputError if it cannot be written.

    The directory must exist and be writable, the suffix must be one of ``suffixes``
    and the path must not be one of ``inputs`` (an output never overwrites an input).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> check_output_file(d / "a.png").name
    'a.png'
    >>> check_output_file(d / "a.txt")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: path: 'a.txt' is not a .png file name (allowed: *.png)
    """
    path = Path(path)
    allowed = ", ".join(f"*{s}" for s in suffixes)
    if path.suffix.lower() not in suffixes:
        raise InputError(f"{what}: {path.name!r} is not a {'/'.join(suffixes)} file name (allowed: {allowed})", key=what)
    parent = path.parent if str(path.parent) else Path(".")
    if parent.exists() and not parent.is_dir():
        raise InputError(f"{what}: '{parent}' is not a directory (allowed: a file in an existing, writable directory)", key=what)
    if not parent.is_dir():
        raise InputError(f"{what}: directory '{parent}' does not exist (allowed: a file in an existing, writable directory)", key=what)
    if path.is_dir():
        raise InputError(f"{what}: '{path}' is a directory (allowed: a file name)", key=what)
    if not _probe_writable(parent) or (path.exists() and not os.access(path, os.W_OK)):
        raise InputError(f"{what}: '{path}' is not writable (allowed: a file in a writable directory)", key=what)
    target = path.resolve()
    for item in inputs:
        if item is not None and Path(item).resolve() == target:
            raise InputError(f"{what}: '{path}' is also an input (allowed: a path that is not read by this command)", key=what)
    return path
