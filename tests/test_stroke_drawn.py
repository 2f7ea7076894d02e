"""``[style].stroke_orientation = "drawn"``: the atlas as drawn on every object projection, mirrored by the
side faced, with an isotropic mip level: one diagonal seen from every side, steadier than the level sets
under a turntable (README, "At the project's flicker step")."""
from __future__ import annotations

import numpy as np
import pytest

from hatchgen.pixels import brightness
from renderer.measure import stroke_metrics as sm
from renderer.measure.crawl import compensated_flicker, turntable_geometry
from renderer.meshes import sphere
from renderer.meshes.shapes import blob, torus_knot
from renderer.scene import effects, parse_scene


def _doubled_angles(renderer, scene, mesh):
    """Structure-tensor doubled-angle unit vectors (N, 2) on the coherent mid tones of ``scene``."""
    image, g = brightness(renderer.render(scene, mesh=mesh)), renderer.gbuffer(scene, mesh=mesh)
    unit, coherence = sm.orientation_field(image)
    return unit[sm.region_mask(g["mask"], g["lighting"], margin=12, band=(0.35, 0.9)) & (coherence > 0.3)]


def test_drawn_compiles_its_own_mapping_and_nothing_else():
    drawn = effects(parse_scene({"style": {"mapping": "object", "stroke_orientation": "drawn"}}))
    assert {"MAPPING_OBJECT", "MAPPING_DRAWN", "MAPPING_LEVEL"} <= drawn and "MAPPING_AXES" not in drawn
    assert "MAPPING_DRAWN" not in effects(parse_scene({}))
    # the surface field and the uv mapping set the orientation themselves
    assert "MAPPING_DRAWN" not in effects(parse_scene({"style": {"mapping": "object", "stroke_orientation": "drawn", "direction": "surface"}}))
    assert "MAPPING_DRAWN" not in effects(parse_scene({"style": {"stroke_orientation": "drawn", "mapping": "uv"}}))


@pytest.mark.parametrize("azimuth", [0.0, 1.5708, 3.1416, -1.5708])
def test_drawn_strokes_keep_one_diagonal_seen_from_every_side(renderer, gl_ctx, azimuth):
    """Seen from +X, +Z, -X and -Z, the first hatch runs along the same diagonal (the doubled angle near
    (0, -1)): s is mirrored by the side faced. Unmirrored, opposite sides would show opposite diagonals;
    the level sets run horizontally (doubled angle (1, 0))."""
    view = {"output": {"size": [512, 512]}, "camera": {"theta": 1.5708, "phi": azimuth, "r": 2.6},
            "light": {"theta": 1.2, "phi": azimuth}}
    mesh = sphere(96)
    drawn = _doubled_angles(renderer, parse_scene({**view, "style": {"mapping": "object", "stroke_orientation": "drawn"}}), mesh)
    assert len(drawn) > 50_000
    assert np.median(drawn[:, 1]) < -0.8 and abs(np.median(drawn[:, 0])) < 0.2, np.median(drawn, axis=0)
    assert np.median(_doubled_angles(renderer, parse_scene({**view, "style": {"mapping": "object"}}), mesh)[:, 0]) > 0.8


@pytest.mark.parametrize("name", ["torus knot", "blob"])
def test_drawn_is_steadier_than_the_level_sets_under_a_turntable(renderer, gl_ctx, name):
    """Motion-compensated flicker (renderer.measure.crawl) of a short turntable at the project's 2-degree
    step, view-dependent shading off: the drawn atlas flickers at most 0.7x the level sets' on the surface
    (measured at 256², 4 frames: knot 0.0033 against 0.0075, blob 0.0036 against 0.0065)."""
    mesh = torus_knot() if name == "torus knot" else blob(5)
    figures = {}
    for orientation in ("level", "drawn"):
        scene = parse_scene({"output": {"size": [256, 256]},
                             "style": {"mapping": "object", "stroke_orientation": orientation, "highlights": False}})
        frames, positions, masks, vps = zip(*turntable_geometry(renderer, scene, frames=4, degrees=8.0, mesh=mesh))
        figures[orientation] = compensated_flicker(frames, positions, masks, vps)
    assert figures["drawn"] < 0.7 * figures["level"], figures
