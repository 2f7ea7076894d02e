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
