"""Motion-compensated turntable flicker (renderer.measure.crawl): the object's motion taken out, crawl left."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.measure import crawl
from renderer.measure.turntable import flicker
from renderer.meshes.shapes import blob
from renderer.scene import parse_scene
from renderer.scene.shaders import SHADER


@pytest.fixture(scope="module")
def bumpy():
    return blob(4)


def turntable(renderer, mesh, frames=4, **style):
    scene = parse_scene({"output": {"size": [256, 256]}, "style": style})
    data = list(crawl.turntable_geometry(renderer, scene, frames=frames, degrees=60.0, mesh=mesh))
    images, positions, masks, vps = (list(x) for x in zip(*data))
    return flicker(images), crawl.compensated_flicker(images, positions, masks, vps)


def test_positions_project_onto_their_own_pixels(renderer, gl_ctx, bumpy):
    g = renderer.gbuffer(parse_scene({"output": {"size": [192, 128]}}), mesh=bumpy)
    coords = crawl.project(g["position"], g["view_projection"], (192, 128))
    ys, xs = np.nonzero(g["mask"])
    assert np.abs(coords[ys, xs] - np.stack([xs, ys], -1)).max() < 0.01


def test_motion_is_taken_out(renderer, gl_ctx, bumpy):
    """Diffuse Phong turning on a turntable: the plain flicker sees the motion, the compensated one nothing."""
    plain, compensated = turntable(renderer, bumpy, shader=SHADER.basic, highlights=False)
    assert plain > 0.01 and compensated < 0.05 * plain, (plain, compensated)


def test_crawling_strokes_are_seen(renderer, gl_ctx, bumpy):
    """Strokes fixed on the screen (direction = screen) slide over the turning surface: the compensated
    flicker is several times that of the object-space default, while the plain flicker is about the same."""
    plain_obj, crawl_obj = turntable(renderer, bumpy)
    plain_scr, crawl_scr = turntable(renderer, bumpy, direction="screen")
    assert crawl_scr > 3 * crawl_obj, (crawl_scr, crawl_obj)
    assert plain_scr < 1.5 * plain_obj, (plain_scr, plain_obj)


def test_pixels_hidden_in_one_frame_do_not_count():
    """A point of frame b that frame a saw behind something else (another position there) is not compared."""
    h = w = 8
    ys, xs = np.mgrid[0:h, 0:w]
    pos = np.stack([(xs + 0.5) / w * 2 - 1, 1 - (ys + 0.5) / h * 2, np.zeros((h, w))], -1)
    other = pos.copy()
    other[:, :4, 2] = 5.0                       # frame a sees another surface on the left half
    mask = np.ones((h, w), bool)
    seen = crawl.visible_in_both(crawl.project(pos, np.eye(4), (w, h)), pos, mask, other, mask)
    assert not seen[:, :4].any() and seen[:, 4:].all()
    d = crawl.pair_difference(np.zeros((h, w)), np.ones((h, w)), other, mask, pos, mask, np.eye(4), window=4)
    assert d["blocks"] == 2 and d["difference"] == 1.0    # the right half only: those blocks differ by 1


def test_depth_level_crawls_less_than_the_screen_level(renderer, gl_ctx, bumpy):
    """With the view-dependent shading off, the object mapping's mip level from the depth (the default)
    leaves less on the surface under a turntable than the GPU's level from the screen derivatives, which
    moves with the view angle."""
    still = {"highlights": False, "silhouettes": False}
    _, depth = turntable(renderer, bumpy, frames=6, **still)
    _, screen = turntable(renderer, bumpy, frames=6, mapping_level="screen", **still)
    assert depth < 0.8 * screen, (depth, screen)


def compensated_excess_of(renderer, mesh, frames=4, **style):
    """The compensated excess of a short turntable against its ground truth (renderer.bench.sweep.Truths)."""
    from renderer.bench.sweep import Truths

    scene = parse_scene({"output": {"size": [128, 128]}, "style": style})
    data = list(crawl.turntable_geometry(renderer, scene, frames=frames, degrees=6.0, mesh=mesh))
    images, positions, masks, vps = (list(x) for x in zip(*data))
    truth = Truths(renderer).turntable(scene, frames=frames, degrees=6.0, mesh=mesh)
    return crawl.compensated_excess(images, truth, positions, masks, vps)


def test_compensated_excess_sees_crawl_not_the_shading(renderer, gl_ctx, bumpy):
    """Against the truth the view-dependent shading cancels (Phong with highlights leaves almost nothing);
    strokes fixed on the screen slide over the surface and leave several times what the object-space
    strokes do."""
    phong = compensated_excess_of(renderer, bumpy, shader=SHADER.basic)
    fixed = compensated_excess_of(renderer, bumpy)
    sliding = compensated_excess_of(renderer, bumpy, direction="screen")
    assert phong < 0.2 * fixed, (phong, fixed)
    assert sliding > 2 * fixed, (sliding, fixed)


def test_compensated_excess_counts_only_blocks_seen_in_both():
    """A surface hidden in one frame of the pair does not count; frames and truth must pair up."""
    h = w = 8
    ys, xs = np.mgrid[0:h, 0:w]
    pos = np.stack([(xs + 0.5) / w * 2 - 1, 1 - (ys + 0.5) / h * 2, np.zeros((h, w))], -1)
    other = pos.copy()
    other[:, :4, 2] = 5.0
    mask = np.ones((h, w), bool)
    frames = [np.zeros((h, w)), np.where(xs < 4, 1.0, 0.5)]       # changes by 1 (hidden) and by 0.5 (seen)
    truth = [np.zeros((h, w))] * 2
    geometry = ([other, pos], [mask, mask], [np.eye(4)] * 2)
    assert crawl.compensated_excess(frames, truth, *geometry, window=4) == 0.5
    with pytest.raises(ValueError, match="differ in length"):
        crawl.compensated_excess(frames, truth[:1], *geometry, window=4)
