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

__all__ = ["atomic_write_bytes", "staging_dir", "check_writable_dir", "named_error"]


def named_error(what: str, detail: str) -> InputError:
    """An InputError about ``what``: a keyword (``out_dir``; the command line names its flag), or a label
    already meant for the reader (``--out``, ``cache directory``), which prefixes the message as it is.

    >>> str(named_error("out_dir", "x")), named_error("out_dir", "x").keyword, str(named_error("--out", "x"))
    ('out_dir: x', 'out_dir', '--out: x')
    """
    if what.isidentifier():
        return InputError(detail, keyword=what)
    return InputError(f"{what}: {detail}")


def check_writable_dir(path: Path, *, what: str = "path") -> Path:
    """Create ``path`` if needed and check it can be written; raise InputError if not."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise named_error(what, f"cannot create directory '{path}' ({exc.strerror or exc})") from None
    if not path.is_dir():
        raise named_error(what, f"'{path}' is not a directory")
    if not os.access(path, os.W_OK | os.X_OK):
        raise named_error(what, f"directory '{path}' is not writable")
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
        raise named_error(what, f"{path.name!r} is not a {'/'.join(suffixes)} file name (allowed: {allowed})")
    parent = path.parent if str(path.parent) else Path(".")
    if parent.exists() and not parent.is_dir():
        raise named_error(what, f"'{parent}' is not a directory (allowed: a file in an existing, writable directory)")
    if not parent.is_dir():
        raise named_error(what, f"directory '{parent}' does not exist (allowed: a file in an existing, writable directory)")
    if path.is_dir():
        raise named_error(what, f"'{path}' is a directory (allowed: a file name)")
    if not _probe_writable(parent) or (path.exists() and not os.access(path, os.W_OK)):
        raise named_error(what, f"'{path}' is not writable (allowed: a file in a writable directory)")
    target = path.resolve()
    for item in inputs:
        if item is not None and Path(item).resolve() == target:
            raise named_error(what, f"'{path}' is also an input (allowed: a path that is not read by this command)")
    return path
