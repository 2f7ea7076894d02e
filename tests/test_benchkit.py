"""hatchgen.benchkit: Pareto front, CSV/Markdown/plot writers, machine info."""
from __future__ import annotations

import csv
import io
import math
import os
import stat

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from hatchgen import benchkit as bk


def brute_front(error, ms):
    pts = list(zip(error, ms))
    out = []
    for i, (e, t) in enumerate(pts):
        if not (math.isfinite(e) and math.isfinite(t)):
            out.append(False)
            continue
        dom = any(math.isfinite(e2) and math.isfinite(t2) and e2 <= e and t2 <= t and (e2 < e or t2 < t)
                  for j, (e2, t2) in enumerate(pts) if j != i)
        out.append(not dom)
    return out


def test_pareto_crafted_points():
    # a: fast+bad, b: dominated by a, c: slow+good, d: same error as a but slower (dominated: tie in error),
    # e: same ms as c but worse (dominated: tie in ms), f: exact duplicate of a (kept), g: middle of the front
    error = [0.5, 0.6, 0.1, 0.5, 0.2, 0.5, 0.3]
    ms = [1.0, 2.0, 10.0, 3.0, 10.0, 1.0, 5.0]
    assert bk.pareto_mask(error, ms).tolist() == [True, False, True, False, False, True, True]


def test_pareto_nan_and_inf_excluded_and_dominate_nothing():
    mask = bk.pareto_mask([float("nan"), 0.5, 0.0, 1.0], [0.1, 1.0, float("inf"), 2.0])
    assert mask.tolist() == [False, True, False, False]
    assert bk.pareto_mask([], []).tolist() == []
    with pytest.raises(ValueError):
        bk.pareto_mask([1, 2], [1])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=1, max_size=25))
def test_pareto_matches_brute_force_definition(points):
    error = [float(p[0]) for p in points]
    ms = [float(p[1]) for p in points]
    mask = bk.pareto_mask(error, ms)
    assert mask.tolist() == brute_front(error, ms)
    assert mask.any()  # finite points always leave a non-empty front
    # the front is a staircase: sorted by ms, error strictly falls across distinct points
    front = sorted({(t, e) for t, e, m in zip(ms, error, mask) if m})
    assert all(e2 < e1 and t2 > t1 for (t1, e1), (t2, e2) in zip(front, front[1:]))


def test_mark_pareto_groups_and_copies():
    rows = [{"g": "x", "error": 1.0, "ms": 1.0}, {"g": "x", "error": 2.0, "ms": 2.0},
            {"g": "y", "error": 3.0, "ms": 3.0}, {"g": "y", "error": 0.5, "ms": 9.0}]
    marked = bk.mark_pareto(rows, group_key="g")
    assert [r["pareto"] for r in marked] == [1, 0, 1, 1]
    assert [r["pareto"] for r in bk.mark_pareto(rows)] == [1, 0, 0, 1]
    assert "pareto" not in rows[0]  # inputs untouched


def test_format_and_csv_round_trip():
    assert bk.format_cell(0.123456789) == "0.1235"
    assert bk.format_cell(float("nan")) == "nan" and bk.format_cell(float("-inf")) == "-inf"
    assert bk.format_cell(np.float32(2.5)) == "2.5" and bk.format_cell(np.bool_(False)) == "0"
    rows = [{"config": 'a, "quoted" b', "error": 0.25, "ms": 12.0, "extra": "ignored"}, {"config": "c"}]
    text = bk.csv_text(rows, ["config", "error", "ms"])
    back = list(csv.DictReader(io.StringIO(text)))
    assert back == [{"config": 'a, "quoted" b', "error": "0.25", "ms": "12"}, {"config": "c", "error": "", "ms": ""}]


def test_markdown_table_stars_and_escaping():
    rows = [{"config": "a|b", "ms": 1.0, "pareto": 1}, {"config": "c", "ms": 2.0, "pareto": 0},
            {"config": "d", "ms": 3.0, "pareto": 1}]
    md = bk.markdown_table(rows, columns=["config", "ms"], headers=["cfg", "time"])
    lines = md.splitlines()
    assert lines[0] == "| front | cfg | time |"
    assert len(lines) == 5 and sum(line.startswith(f"| {bk.STAR} |") for line in lines) == 2
    assert "a\\|b" in lines[2] and lines[3].startswith("|  | c |")
    with pytest.raises(ValueError):
        bk.markdown_table(rows, columns=["config"], headers=["a", "b"])


def test_cpu_name_from_file_and_fallback(tmp_path):
    p = tmp_path / "cpuinfo"
    p.write_text("processor : 0\nvendor_id : X\nmodel name\t:   AMD  EPYC 7B13\nmodel name : other\n")
    assert bk.cpu_name(p) == "AMD EPYC 7B13"
    assert bk.cpu_name(tmp_path / "missing") != ""


def _fake_smi(tmp_path, body):
    exe = tmp_path / "nvidia-smi"
    exe.write_text("#!/bin/sh\n" + body)
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    return str(tmp_path)


def test_gpu_name_from_nvidia_smi(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", _fake_smi(tmp_path, 'echo "NVIDIA H100 80GB HBM3"\necho "NVIDIA H100 80GB HBM3"\n'))
    assert bk.gpu_name() == "NVIDIA H100 80GB HBM3; NVIDIA H100 80GB HBM3"
    monkeypatch.setenv("PATH", _fake_smi(tmp_path, "echo 'no devices' >&2\nexit 9\n"))
    assert bk.gpu_name() == "none"
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    assert bk.gpu_name() == "none"


def test_machine_info_and_header():
    info = bk.machine_info(gl_renderer="llvmpipe (LLVM 15)", date="2030-01-01")
    assert info["renderer"] == "llvmpipe (LLVM 15)" and info["date"] == "2030-01-01"
    assert info["cpu"] == bk.cpu_name() and info["cores"] == os.cpu_count()
    assert bk.machine_info(gl_renderer="")["renderer"] == "n/a"
    head = bk.machine_header(info, title="T", notes=["note one"])
    assert "`llvmpipe (LLVM 15)`" in head and info["cpu"] in head and head.endswith("- note one")


def test_growth_exponent():
    x = np.array([128, 256, 512, 1024]) ** 2
    assert bk.growth_exponent(x, 3e-6 * x ** 1.5) == pytest.approx(1.5)
    assert bk.growth_exponent(x, [5, 5, 5, 5]) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError):
        bk.growth_exponent([1], [1])
    with pytest.raises(ValueError):
        bk.growth_exponent([1, 2], [0, 1])


def test_plot_pareto_png(tmp_path):
    rows = [{"g": "a", "config": "a one", "error": 0.3, "ms": 1.0, "pareto": 1},
            {"g": "a", "config": "a two", "error": 0.4, "ms": 5.0, "pareto": 0},
            {"g": "b", "config": "b one", "error": 0.1, "ms": 50.0, "pareto": 1}]
    path = bk.plot_pareto(tmp_path / "sub" / "p.png", rows, group_key="g", title="t")
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size == (900, 600)
        rgb = np.asarray(im.convert("RGB")).reshape(-1, 3)
    # matplotlib's C0 (blue) and C1 (orange) points are drawn
    assert (np.abs(rgb.astype(int) - (31, 119, 180)).sum(axis=1) < 30).any()
    assert (np.abs(rgb.astype(int) - (255, 127, 14)).sum(axis=1) < 30).any()
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["p.png"]  # no temp files left
