"""The viewer's state machine, free of GL and windows: keys and mouse drags -> scene changes.

A :class:`ViewerState` holds the current :class:`~renderer.scene.Scene`.
Its ``on_*`` methods return a new state (the old one is unchanged), so every
control can be tested without a window. Controls follow the seed:

- left drag orbits the camera in θ/φ, right drag moves r, middle drag orbits
  the light, the wheel zooms (r); θ is clamped to [0.01, π − 0.01], φ wrapped
  to [0, 2π) and r clamped by :func:`renderer.scene.camera.clamp_orbit` (and to the scene's 1e6);
- keys ``b t p o i u w f`` pick a style (:data:`STYLE_KEYS`), ``m`` toggles
  seed/array pen-and-ink, ``l`` vertex/fragment lighting; ``s``, ``h`` and
  ``Esc`` are commands for the window (:data:`COMMAND_KEYS`).

Examples
--------
>>> from renderer.scene import parse_scene
>>> state = ViewerState(parse_scene({}))
>>> state, command = state.on_key("t")
>>> state.scene.style.shader, command
('toon', None)
>>> state = state.on_drag("left", 100, 0)
>>> round(state.scene.camera.phi, 6)
1.0
>>> state.on_key("escape")[1]
'quit'
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from renderer.scene.camera import clamp_orbit
from renderer.scene import Scene
from hatchgen.names import PRESET
from renderer.scene.shaders import REGISTRY, SHADER

__all__ = ["ViewerState", "STYLE_KEYS", "TOGGLE_KEYS", "COMMAND_KEYS", "CONTROLS", "ORBIT_PER_PIXEL",
           "RADIUS_PER_PIXEL", "ZOOM_PER_CLICK", "SCENE_R_MAX", "help_text", "style_overrides"]

#: radians of θ/φ per pixel of a left (camera) or middle (light) drag
ORBIT_PER_PIXEL = 0.01
#: change of r per pixel of a right drag (dragging up moves closer)
RADIUS_PER_PIXEL = 0.02
#: factor on r per wheel click away from the viewer (zoom in: r times 0.9 per click)
ZOOM_PER_CLICK = 0.9
#: largest r a scene accepts ([camera].r and [light].r are validated in [-1e6, 1e6])
SCENE_R_MAX = 1e6

#: style keys, as the seed: each sets these scene keys
STYLE_KEYS = {
    "b": {"style.shader": SHADER.basic},
    "t": {"style.shader": SHADER.toon},
    "p": {"style.shader": SHADER.penink, "style.atlas": PRESET.pencil},
    "o": {"style.shader": SHADER.penink, "style.atlas": PRESET.crosshatch},
    "i": {"style.shader": SHADER.penink, "style.atlas": PRESET.comic},
    "u": {"style.shader": SHADER.penink, "style.atlas": PRESET.bricks},
    "w": {"style.shader": SHADER.wireframe},
    "f": {"style.shader": SHADER.textured},
}
#: keys that flip a two-valued scene key
TOGGLE_KEYS = {"m": ("style.mode", ("seed", "array")), "l": ("style.lighting", ("vertex", "fragment"))}
#: keys that are commands for the window rather than scene changes
COMMAND_KEYS = {"s": "screenshot", "h": "help", "escape": "quit"}

#: (control, action) rows of the help text and the README table
CONTROLS = (
    ("left drag", "orbit the camera (θ clamped to [0.01, π−0.01], φ wrapped to [0, 2π))"),
    ("right drag", "move the camera distance r (drag up: closer)"),
    ("middle drag", "orbit the light in θ/φ"),
    ("wheel", "zoom (r × 0.9 per click towards the model)"),
    ("b", "basic Phong lighting"),
    ("t", "toon shading (diffuse, specular and edge ramps)"),
    ("p", "pen-and-ink, hand-drawn cross-hatching (atlas pencil)"),
    ("o", "pen-and-ink, generated cross-hatching (atlas crosshatch)"),
    ("i", "pen-and-ink, hand-drawn stippling (atlas comic)"),
    ("u", "pen-and-ink, generated bricks (atlas bricks)"),
    ("w", SHADER.wireframe),
    ("f", "textured (the atlas strip, uv-mapped)"),
    ("m", "pen-and-ink mode: seed (5-tile strip) / array (texture array, blended)"),
    ("l", "lighting: per vertex / per fragment"),
    ("s", "screenshot of the window's framebuffer to ./hatchrender_<n>.png (path printed on stdout)"),
    ("h", "print this help"),
    ("Esc", "quit"),
)


def help_text() -> str:
    """The controls as aligned text lines.

    Examples
    --------
    >>> help_text().splitlines()[1].split()[:2]
    ['left', 'drag']
    """
    width = max(len(c) for c, _ in CONTROLS)
    return "\n".join(["hatchrender view controls:"] + [f"  {c:<{width}}  {a}" for c, a in CONTROLS])


def style_overrides(key: str) -> dict:
    """The ``{"section.key": value}`` changes a style key makes (``{}`` for other keys).

    Examples
    --------
    >>> style_overrides("u")
    {'style.shader': 'penink', 'style.atlas': 'bricks'}
    """
    return dict(STYLE_KEYS.get(key, {}))


def _orbit(theta, phi, r, *, name="camera") -> tuple:
    """:func:`clamp_orbit`, with r also kept within what a scene accepts (:data:`SCENE_R_MAX`)."""
    theta, phi, r, _ = clamp_orbit(theta, phi, min(float(r), SCENE_R_MAX), name=name)
    return theta, phi, r


def _polar(vector) -> tuple:
    """(θ, φ, r) of a vector in the seed's convention ``r·(sinθ·cosφ, cosθ, sinθ·sinφ)``."""
    x, y, z = (float(v) for v in vector)
    r = math.sqrt(x * x + y * y + z * z)
    theta = math.acos(max(-1.0, min(1.0, y / r))) if r > 0 else math.pi / 2
    return theta, math.atan2(z, x) % (2.0 * math.pi), r


@dataclass(frozen=True)
class ViewerState:
    """The viewer's scene; every event gives a new state.

    Parameters
    ----------
    scene : Scene
        The scene being shown; ``scene.output.size`` is the window's framebuffer size.
    """

    scene: Scene

    def _with(self, **changes) -> "ViewerState":
        return ViewerState(self.scene.replace(**changes)) if changes else self

    # -- keys --------------------------------------------------------------
    def on_key(self, key: str) -> tuple:
        """``(new state, command)`` for a key name (``"b"``, ``"escape"``, ...); command is None or
        one of ``screenshot``, ``help``, ``quit``. Unknown keys change nothing.

        Examples
        --------
        >>> from renderer.scene import parse_scene
        >>> s, _ = ViewerState(parse_scene({})).on_key("m")
        >>> s.scene.style.mode
        'seed'
        >>> ViewerState(parse_scene({})).on_key("s")[1]
        'screenshot'
        """
        key = key.lower()
        if key in STYLE_KEYS:
            return self._with(**STYLE_KEYS[key]), None
        if key in TOGGLE_KEYS:
            dotted, (first, second) = TOGGLE_KEYS[key]
            section, name = dotted.split(".")
            current = getattr(getattr(self.scene, section), name)
            return self._with(**{dotted: second if current == first else first}), None
        return self, COMMAND_KEYS.get(key)

    # -- mouse -------------------------------------------------------------
    def on_drag(self, button: str, dx: float, dy: float) -> "ViewerState":
        """Apply a drag of (dx, dy) pixels (dy > 0 = upwards) with ``left``, ``right`` or ``middle``.

        Examples
        --------
        >>> from renderer.scene import parse_scene
        >>> s = ViewerState(parse_scene({})).on_drag("left", 0, 1000)
        >>> s.scene.camera.theta
        0.01
        >>> round(ViewerState(parse_scene({})).on_drag("right", 0, 50).scene.camera.r, 6)
        2.5
        """
        if button == "left":
            cam = self.scene.camera
            theta, phi, r = _orbit(cam.theta - dy * ORBIT_PER_PIXEL, cam.phi + dx * ORBIT_PER_PIXEL, cam.r)
            return self._with(**{"camera.theta": theta, "camera.phi": phi, "camera.r": r})
        if button == "right":
            return self._set_radius(self.scene.camera.r - dy * RADIUS_PER_PIXEL)
        if button == "middle":
            return self._orbit_light(-dy * ORBIT_PER_PIXEL, dx * ORBIT_PER_PIXEL)
        return self

    def on_scroll(self, clicks: float) -> "ViewerState":
        """Zoom by wheel clicks (> 0: towards the model, r × 0.9 per click).

        Examples
        --------
        >>> from renderer.scene import parse_scene
        >>> round(ViewerState(parse_scene({})).on_scroll(2).scene.camera.r, 6)
        2.835
        """
        return self._set_radius(self.scene.camera.r * ZOOM_PER_CLICK ** clicks)

    def on_resize(self, width: int, height: int) -> "ViewerState":
        """The window's framebuffer is now ``width`` x ``height`` (sizes below 1 become 1)."""
        size = (max(1, int(width)), max(1, int(height)))
        return self if size == tuple(self.scene.output.size) else self._with(**{"output.size": list(size)})

    def _set_radius(self, r: float) -> "ViewerState":
        cam = self.scene.camera
        theta, phi, r = _orbit(cam.theta, cam.phi, r)
        return self._with(**{"camera.theta": theta, "camera.phi": phi, "camera.r": r})

    def _orbit_light(self, dtheta: float, dphi: float) -> "ViewerState":
        li = self.scene.light
        if li.directional is not None:  # a light at infinity stays at infinity: turn its direction
            theta, phi, _ = _polar(li.directional)
            theta, phi, _ = _orbit(theta + dtheta, phi + dphi, 1.0, name="light")
            s = math.sin(theta)
            return self._with(**{"light.directional": [s * math.cos(phi), math.cos(theta), s * math.sin(phi)]})
        changes = {}
        if li.position is not None:  # a point light given by position becomes polar, same place
            theta, phi, r = _polar(li.position)
            changes["light.position"] = None
        else:
            theta, phi, r = li.theta, li.phi, li.r
        theta, phi, r = _orbit(theta + dtheta, phi + dphi, r, name="light")
        changes.update({"light.theta": theta, "light.phi": phi, "light.r": r})
        return self._with(**changes)

    # -- text --------------------------------------------------------------
    def describe(self, *, digits: int = 4) -> str:
        """Style, camera and light as one line (no fps), angles and distances with ``digits`` decimals.

        Examples
        --------
        >>> from renderer.scene import parse_scene
        >>> ViewerState(parse_scene({"output": {"size": [64, 48]}})).describe()
        'penink crosshatch array fragment | camera theta=1.2000 phi=0.0000 r=3.5000 | light theta=0.8000 phi=0.5000 r=10.0000 | 64x48'
        """
        st, cam, li = self.scene.style, self.scene.camera, self.scene.light
        style = [st.shader]
        shader = REGISTRY[st.shader]
        if shader.can("ATLAS_MODES"):
            style += [st.atlas.rsplit("/", 1)[-1], st.mode]
        if shader.lit and not shader.per_fragment:
            style.append(st.lighting)
        if li.directional is not None:
            light = "light directional " + " ".join(f"{v:.{digits}f}" for v in li.directional)
        elif li.position is not None:
            light = "light position " + " ".join(f"{v:.{digits}f}" for v in li.position)
        else:
            light = f"light theta={li.theta:.{digits}f} phi={li.phi:.{digits}f} r={li.r:.{digits}f}"
        w, h = self.scene.output.size
        return (f"{' '.join(style)} | camera theta={cam.theta:.{digits}f} phi={cam.phi:.{digits}f} "
                f"r={cam.r:.{digits}f} | {light} | {w}x{h}")

    def camera_light(self) -> dict:
        """The camera and light keys at full precision, as ``Scene.replace`` overrides (for a repeat render).

        Examples
        --------
        >>> from renderer.scene import parse_scene
        >>> ViewerState(parse_scene({})).camera_light()["camera.r"]
        3.5
        """
        cam, li = self.scene.camera, self.scene.light
        out = {"camera.theta": cam.theta, "camera.phi": cam.phi, "camera.r": cam.r}
        if li.directional is not None:
            out["light.directional"] = list(li.directional)
        elif li.position is not None:
            out["light.position"] = list(li.position)
        else:
            out.update({"light.theta": li.theta, "light.phi": li.phi, "light.r": li.r})
        return out
