"""The one place a GL context is created: standalone EGL (headless) or an existing window's.

A missing or broken EGL/GL stack becomes a one-line :class:`~hatchgen.errors.InputError`
that says which library was tried, what the loader said, and what to install.
"""
from __future__ import annotations

import ctypes.util
import os

from hatchgen.errors import InputError

__all__ = ["create_context", "make_current", "GLContextError", "INSTALL_HINT"]

INSTALL_HINT = "install EGL and Mesa (Debian/Ubuntu: apt-get install libegl1 libgl1-mesa-dri libegl-mesa0)"


class GLContextError(InputError):
    """No usable OpenGL context (exit code 2, one line)."""


def _library(kind: str, given: str | None) -> str:
    env = {"EGL": "GLCONTEXT_LINUX_LIBEGL", "GL": "GLCONTEXT_LINUX_LIBGL"}[kind]
    return given or os.environ.get(env) or ctypes.util.find_library(kind) or f"lib{kind}.so.1 (not found by ctypes.util.find_library)"


def make_current(ctx) -> None:
    """Make ``ctx`` current and leave it current (creating another context, e.g. in the CLI, switches).

    moderngl's only make-current is ``Context.__enter__``; its ``__exit__`` would restore the
    context current at creation time (none, for standalone EGL), so it is deliberately not called.
    """
    ctx.__enter__()


def create_context(*, backend: str = "egl", require: int = 450, window: bool = False,
                   libegl: str | None = None, libgl: str | None = None):
    """Create a moderngl context.

    Parameters
    ----------
    backend : str
        ``"egl"`` (headless, the default) — the only standalone backend used here.
    require : int
        Minimum GL version code (450 = 4.5 core; llvmpipe offers it).
    window : bool
        Attach to the current window's context (viewer) instead of creating one.
    libegl, libgl : str, optional
        Library paths to load instead of the system's (tests simulate a missing library with these).

    Returns
    -------
    moderngl.Context

    Examples
    --------
    >>> ctx = create_context()
    >>> ctx.version_code >= 450
    True
    >>> ctx.release()
    """
    import moderngl

    if window:
        try:
            return moderngl.create_context(require=require)
        except Exception as exc:
            raise GLContextError(f"GL context: no current window context ({' '.join(str(exc).split())})") from None
    if backend != "egl":
        raise InputError(f"{backend!r} is not supported (allowed: egl)", keyword="backend")
    egl, gl = _library("EGL", libegl), _library("GL", libgl)
    kwargs = {k: v for k, v in (("libegl", libegl), ("libgl", libgl)) if v}
    try:
        ctx = moderngl.create_standalone_context(backend="egl", require=require, **kwargs)
    except Exception as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise GLContextError(
            f"GL context: EGL context creation failed (tried libEGL={egl}, libGL={gl}): {reason}; {INSTALL_HINT}"
        ) from None
    if ctx.version_code < require:
        found = ctx.version_code
        ctx.release()
        raise GLContextError(f"GL context: OpenGL {found} is older than the required {require}; {INSTALL_HINT}")
    return ctx
