"""Turntable frames and the flicker metric; the turntable CLI."""
from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

from renderer.measure import turntable as tt


def scene(**changes):
    from renderer.bench.sweep import base_scene

    return base_scene(size=64, samples=0, atlas_size=64, **changes)


def test_turntable_scenes_advance_the_azimuth_only():
    frames = tt.turntable_scenes(scene(), frames=3, degrees=90)
    assert [round(s.camera.phi, 6) for s in frames] == [0.0, round(np.pi / 6, 6), round(np.pi / 3, 6)]
    assert all(s.camera.theta == frames[0].camera.theta and s.camera.r == frames[0].camera.r for s in frames)


def test_flicker_of_a_static_scene_is_zero_and_of_a_turntable_positive(renderer):
    still = tt.render_turntable(renderer, scene(), frames=3, degrees=0.0)
    turning = tt.render_turntable(renderer, scene(), frames=3, degrees=60.0)
    assert tt.flicker(still) == 0.0
    assert tt.flicker(turning) > 1e-3


def test_windowed_brightness_and_excess_flicker():
    a = np.zeros((8, 8, 3), np.uint8)
    b = a.copy()
    b[:4, :4] = 255  # one of four 4x4 windows turns white
    assert tt.windowed_brightness(b, window=4).round(6).tolist() == [[1.0, 0.0], [0.0, 0.0]]
    assert tt.flicker([a, b], window=4) == pytest.approx(0.25)
    assert tt.excess_flicker([a, b], [a, a], window=4) == pytest.approx(0.25)
    assert tt.excess_flicker([a, b], [a.astype(float), b / 255.0], window=4) == pytest.approx(0.0)
    with pytest.raises(ValueError):
        tt.excess_flicker([a, b], [a], window=4)


def test_cli_writes_a_gif_of_n_frames_and_prints_flicker(tmp_path):
    import imageio.v2 as imageio

    from renderer.cli import cli

    out = tmp_path / "t.gif"
    res = CliRunner().invoke(cli, ["turntable", "--frames", "3", "--size", "48x40", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "flicker: " in res.output and float(res.output.split("flicker: ")[1].split()[0]) > 0
    frames = imageio.mimread(out)
    assert len(frames) == 3 and frames[0].shape[:2] == (40, 48)


def test_cli_rejects_other_suffixes_and_mp4_without_ffmpeg(tmp_path, monkeypatch):
    import sys

    from renderer.cli import main

    assert main(["turntable", "--out", str(tmp_path / "t.png")]) == 2
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails as if not installed
    assert main(["turntable", "--frames", "1", "--out", str(tmp_path / "t.mp4")]) == 2
    assert not (tmp_path / "t.mp4").exists()


@pytest.mark.parametrize("frames, shape, window", [(2, (16, 16), 8), (36, (64, 64), 8), (7, (50, 33), 3),
                                                   (5, (300, 260), 1), (1, (8, 8), 8)])
def test_flicker_meter_equals_flicker_bit_for_bit(frames, shape, window):
    rng = np.random.default_rng(frames)
    seq = [rng.integers(0, 256, (*shape, 3), dtype=np.uint8) for _ in range(frames)]
    meter = tt.FlickerMeter(frames, window=window)
    for f in seq:
        meter.add(f)
    assert meter.value == tt.flicker(seq, window=window)


def test_flicker_meter_needs_its_frame_count():
    meter = tt.FlickerMeter(3)
    meter.add(np.zeros((8, 8, 3), np.uint8))
    with pytest.raises(ValueError, match="1 of its 3"):
        meter.value
    meter.add(np.zeros((8, 8, 3), np.uint8))
    meter.add(np.zeros((8, 8, 3), np.uint8))
    with pytest.raises(ValueError, match="one too many"):
        meter.add(np.zeros((8, 8, 3), np.uint8))


class CountingRenderer:
    def __init__(self):
        self.calls = 0

    def render(self, scene, mesh=None):
        self.calls += 1
        return np.full((4, 4, 3), self.calls, np.uint8)


def test_iter_turntable_renders_a_frame_only_when_asked():
    r = CountingRenderer()
    frames = tt.iter_turntable(r, scene(), frames=10000)
    assert r.calls == 0
    assert int(next(frames)[0, 0, 0]) == 1 and r.calls == 1
    assert int(next(frames)[0, 0, 0]) == 2 and r.calls == 2


def test_streamed_gif_frames_are_pillows_own_one_frame_gifs(tmp_path):
    import io

    from PIL import Image, ImageSequence

    from renderer.animation import open_animation

    rng = np.random.default_rng(3)
    seq = [rng.integers(0, 256, (24, 40, 3), dtype=np.uint8) for _ in range(4)]
    seq[2] = np.repeat(seq[2][..., :1], 3, axis=2)  # a gray frame: a smaller palette
    with open_animation(tmp_path / "a.gif", fps=12) as add:
        for f in seq:
            add(f)
    im = Image.open(tmp_path / "a.gif")
    got = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
    expected = []
    for f in seq:
        buf = io.BytesIO()
        Image.fromarray(f).save(buf, format="GIF")
        expected.append(np.asarray(Image.open(buf).convert("RGB")))
    assert len(got) == 4 and all(np.array_equal(a, b) for a, b in zip(got, expected))
    assert im.info["loop"] == 0 and im.info["duration"] == 80


def test_a_failed_animation_leaves_no_file(tmp_path):
    from renderer.animation import open_animation

    with pytest.raises(RuntimeError):
        with open_animation(tmp_path / "a.gif", fps=12) as add:
            add(np.zeros((8, 8, 3), np.uint8))
            raise RuntimeError("render failed")
    assert list(tmp_path.iterdir()) == []
