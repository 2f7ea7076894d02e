"""The interactive viewer: a pyglet window on the same :class:`~renderer.gpu.pipeline.Renderer` as ``render``.

The window's GL context is attached through :func:`renderer.gpu.context.create_context`
(``window=True``), the Renderer draws the scene into its own offscreen
framebuffer (MSAA resolved) exactly as for ``hatchrender render``, and the
result is blitted into the window's back buffer (``ctx.copy_framebuffer``):
there is no second copy of the shading code. Events go through the GL-free
:class:`~renderer.viewer.state.ViewerState`. A frame is drawn only when the
state changed or the window was exposed or resized; resizing releases the old
framebuffers (re-created at the new size by the next draw).

``s`` reads the window's back buffer right after the blit and writes it,
atomically, to ``<dir>/hatchrender_<n>.png`` (next free n) and prints the path
on stdout. Messages and the status line (mode, camera, light, ms per frame) go
to stderr: one line rewritten in place on a terminal, otherwise a line per
change at most every 0.5 s. The window caption shows the same.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from hatchgen.errors import InputError
from renderer.scene import Scene
from renderer.viewer.state import ViewerState, help_text

__all__ = ["Viewer", "open_window", "next_screenshot_path", "CAPTION"]

CAPTION = "hatchrender view"
_BUTTONS = (("left", 1), ("middle", 2), ("right", 4))  # pyglet.window.mouse bit values
_GL_CONFIGS = ((4, 5), (3, 3), None)


def next_screenshot_path(directory, *, prefix: str = "hatchrender_") -> Path:
    """``directory/hatchrender_<n>.png`` with the smallest n >= 1 not taken yet.

    Examples
    --------
    >>> import tempfile
    >>> d = tempfile.mkdtemp()
    >>> next_screenshot_path(d).name
    'hatchrender_1.png'
    >>> _ = (Path(d) / "hatchrender_1.png").write_bytes(b"")
    >>> next_screenshot_path(d).name
    'hatchrender_2.png'
    """
    n = 1
    while (Path(directory) / f"{prefix}{n}.png").exists():
        n += 1
    return Path(directory) / f"{prefix}{n}.png"


def open_window(size: tuple, *, caption: str = CAPTION):
    """A resizable pyglet window with a current GL context (4.5 core, else 3.3, else the default config).

    Raises :class:`InputError` with the display name and pyglet's message when no window can be opened.
    """
    import pyglet

    pyglet.options["shadow_window"] = False  # one GL context: the window's
    pyglet.options["debug_gl"] = False  # pyglet's own glGetError checks would raise on moderngl's state
    try:
        import pyglet.window
    except Exception as exc:  # pragma: no cover - import of the xlib backend failed
        raise InputError(f"DISPLAY: {os.environ.get('DISPLAY')!r} cannot be used ({_one_line(exc)}); "
                         "run under an X server (e.g. Xvfb :99 & DISPLAY=:99 hatchrender view)") from None
    errors = []
    for version in _GL_CONFIGS:
        kwargs = {"double_buffer": True}
        if version is not None:
            kwargs.update(major_version=version[0], minor_version=version[1], forward_compatible=True)
        try:
            config = pyglet.gl.Config(**kwargs)
            return pyglet.window.Window(int(size[0]), int(size[1]), caption=caption, resizable=True,
                                        config=config, vsync=False)
        except Exception as exc:
            errors.append(f"{version or 'default'}: {_one_line(exc)}")
            if "display" in type(exc).__name__.lower() or "display" in str(exc).lower():
                break
    raise InputError(f"DISPLAY: {os.environ.get('DISPLAY')!r}: no GL window could be opened ({'; '.join(errors)}); "
                     "run under an X server with GLX (e.g. Xvfb :99 -screen 0 1024x768x24 +extension GLX)")


def _one_line(exc) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


class Viewer:
    """A window showing a scene, driven by the seed's mouse and keys.

    Parameters
    ----------
    scene : Scene
        The first scene; ``scene.output.size`` is the initial window size.
    screenshot_dir : path
        Where ``s`` writes ``hatchrender_<n>.png``.
    out, err : file
        Streams for screenshot paths (stdout) and messages / status (stderr).
    window, ctx, renderer : optional
        A pyglet window (``get_framebuffer_size``, ``push_handlers``), its moderngl context and a
        :class:`~renderer.gpu.pipeline.Renderer` on it; default: a new window, its context and a Renderer
        (tests pass stand-ins to drive :meth:`draw_frame` without a display).
    """

    def __init__(self, scene: Scene, *, screenshot_dir=".", out=None, err=None, window=None, ctx=None,
                 renderer=None):
        self.out = out or sys.stdout
        self.err = err or sys.stderr
        self.screenshot_dir = Path(screenshot_dir)
        self.window = window if window is not None else open_window(scene.output.size)
        if ctx is None:
            from renderer.gpu.context import create_context

            ctx = create_context(window=True)
        if renderer is None:
            from renderer.gpu.pipeline import Renderer

            renderer = Renderer(ctx)
        self.ctx, self.renderer = ctx, renderer
        fw, fh = self.window.get_framebuffer_size()
        self.state = ViewerState(scene).on_resize(fw, fh)
        self.last_good = None      # the last state that drew without error
        self._dirty = True
        self._quit = False
        self._frame_ms = 0.0
        self._status_text = ""
        self._status_time = 0.0
        self._tty = hasattr(self.err, "isatty") and self.err.isatty()
        self.window.push_handlers(self)

    # -- pyglet events (handlers return True: handled, so pyglet's defaults do not run) ----------
    def on_key_press(self, symbol, modifiers):
        from pyglet.window import key as keys

        name = keys.symbol_string(symbol).lower()
        new, command = self.state.on_key(name)
        self._set_state(new)
        if command == "quit":
            self._quit = True
        elif command == "help":
            self._message(help_text())
        elif command == "screenshot":
            self.screenshot()
        return True

    def on_mouse_drag(self, x, y, dx, dy, buttons, modifiers):
        new = self.state
        for name, bit in _BUTTONS:
            if buttons & bit:
                new = new.on_drag(name, dx, dy)
        self._set_state(new)
        return True

    def on_mouse_scroll(self, x, y, scroll_x, scroll_y):
        self._set_state(self.state.on_scroll(scroll_y))
        return True

    def on_resize(self, width, height):
        fw, fh = self.window.get_framebuffer_size()
        new = self.state.on_resize(fw, fh)
        if new is not self.state:
            self.renderer.release_framebuffers()
        self._set_state(new)
        self._dirty = True
        return True

    def on_expose(self):
        self._dirty = True
        return True

    def on_draw(self):
        self._dirty = True
        return True

    def on_close(self):
        self._quit = True
        return True

    # -- drawing -----------------------------------------------------------------------------
    def _set_state(self, new: ViewerState):
        if new is not self.state:
            self.state = new
            self._dirty = True

    def draw_frame(self) -> bool:
        """Draw the current state into the window's back buffer; on bad input go back to the last good state."""
        from hatchgen import presets

        generated = len(presets.GENERATED)
        start = time.perf_counter()
        try:
            if self.state.scene.camera.auto:   # keep the turned default view, so a drag starts from what is shown
                import dataclasses

                framed = self.renderer.framed(self.state.scene, self.renderer.mesh(self.state.scene))[0]
                if framed is not self.state.scene:
                    self.state = dataclasses.replace(self.state, scene=framed)
            fbo = self.renderer.draw(self.state.scene)
        except InputError as exc:
            self._message(f"hatchrender view: {exc} (back to the last state that drew)")
            if self.last_good is None or self.last_good is self.state:
                raise
            self.state = self.last_good
            fbo = self.renderer.draw(self.state.scene)
        self.ctx.copy_framebuffer(self.ctx.screen, fbo)
        self.ctx.finish()
        self._frame_ms = (time.perf_counter() - start) * 1e3
        for key in presets.GENERATED[generated:]:
            self._message(f"hatchrender view: generated {key} (cached on disk)")
        self.last_good = self.state
        self._dirty = False
        return True

    def present(self):
        """Draw the current state and show it."""
        self.draw_frame()
        self.window.flip()
        self._status()

    def screenshot(self) -> Path:
        """Draw, read the window's framebuffer, write it to the next ``hatchrender_<n>.png``; print the path."""
        import numpy as np

        from renderer.cli.helpers import write_png

        self.draw_frame()
        w, h = self.state.scene.output.size
        # blit the back buffer into a plain framebuffer and read that: reading ctx.screen directly
        # works but leaves GL_INVALID_OPERATION (moderngl selects a colour attachment on framebuffer 0)
        copy = self.ctx.framebuffer([self.ctx.renderbuffer((w, h), 4)])
        try:
            self.ctx.copy_framebuffer(copy, self.ctx.screen)
            data = copy.read(viewport=(0, 0, w, h), components=3, alignment=1)
        finally:
            copy.color_attachments[0].release()
            copy.release()
        image = np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1]
        path = write_png(next_screenshot_path(self.screenshot_dir), np.ascontiguousarray(image))
        self.window.flip()
        print(path, file=self.out, flush=True)
        self._message(f"hatchrender view: saved {path}: {self.state.describe(digits=6)}")
        return path

    def _message(self, text: str):
        """A message line on stderr (on a terminal: after clearing the status line, which comes back next frame)."""
        if self._tty:
            self.err.write("\r\x1b[K")
            self._status_text = ""
        print(text, file=self.err, flush=True)

    def _status(self, *, force: bool = False):
        text = f"{self.state.describe()} | {self._frame_ms:.1f} ms/frame ({1e3 / max(self._frame_ms, 1e-3):.0f} fps)"
        now = time.monotonic()
        if text == self._status_text and not force:
            return
        if not force and now - self._status_time < (0.25 if self._tty else 0.5):
            return
        self._status_text, self._status_time = text, now
        self.window.set_caption(f"{CAPTION}: {text}")
        if self._tty:
            self.err.write("\r" + text + "\x1b[K")
            self.err.flush()
        else:
            print(text, file=self.err, flush=True)

    def run(self):
        """Process events until Esc or the window is closed; returns 0."""
        self._message("hatchrender view: press h for help, Esc to quit")
        try:
            with self.renderer:  # released on the way out; close() then finds it released
                while not self._quit:
                    self.window.dispatch_events()
                    if self._quit:
                        break
                    if self._dirty:
                        self.present()
                    else:
                        self._status()
                        time.sleep(0.005)
                self._status(force=True)
        finally:
            if self._tty:
                self.err.write("\n")
            self.close()
        return 0

    def close(self):
        """Release the Renderer's GPU objects (a second release does nothing), then the window."""
        if self.renderer is not None:
            self.renderer.release()
            self.renderer = None
        if self.window is not None:
            self.window.close()
            self.window = None
