"""Quick long-run checks (the full 1000-frame / 200-atlas run is bench/longrun.py).

One process renders a 150-frame turntable with one Renderer and generates 40 atlases; after a
warm-up, resident memory stays within tolerance and the live GL objects stay exactly constant.
"""
from __future__ import annotations

import importlib.util
import statistics
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench" / "longrun.py"


@pytest.fixture(scope="module")
def longrun():
    spec = importlib.util.spec_from_file_location("hatchgen_bench_longrun", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _median_growth(samples, warm_index) -> float:
    """Median RSS of the last third of the samples over the median just after warm-up (noise-robust)."""
    tail = [s["rss"] for s in samples[warm_index:]]
    third = max(1, len(tail) // 3)
    early, late = statistics.median(tail[:third]), statistics.median(tail[-third:])
    return (late - early) / early


def test_rss_and_probe_helpers(longrun):
    assert 10 * 2**20 < longrun.rss_bytes() < 64 * 2**30
    grown = longrun.growth([{"rss": 100}, {"rss": 100}, {"rss": 106}], "rss", 1)
    assert grown == pytest.approx(0.06)


@pytest.mark.slow
def test_turntable_150_frames_is_flat(longrun):
    result = longrun.turntable(frames=150, size=64, every=10, warmup=0.2)
    assert result["renderer_objects"] == [result["samples"][-1]["renderer"]], result["renderer_objects"]
    assert len(result["moderngl_objects"]) == 1, result["moderngl_objects"]
    assert result["new_names"] == [(0, 0, 0)], f"GL objects created per frame: {result['new_names']}"
    assert _median_growth(result["samples"], result["warm_index"]) <= 0.05
    assert result["rss_last"] <= result["rss_warm"] * 1.05 + 4 * 2**20


@pytest.mark.slow
def test_40_atlas_generations_are_flat(longrun):
    # stipple takes ~0.5 s per atlas at any size; the bench (all three styles, 200 runs) covers it
    result = longrun.atlases(count=40, size=64, every=4, warmup=0.2, styles=("crosshatch", "bricks"))
    assert _median_growth(result["samples"], result["warm_index"]) <= 0.05
    assert result["rss_max"] <= result["rss_warm"] * 1.10 + 8 * 2**20
