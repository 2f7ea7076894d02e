"""Shared pieces of the accuracy-versus-time benchmarks (atlas and render side).

Pure Python + numpy (matplotlib is imported lazily, only by :func:`plot_pareto`),
no GL: the render benchmark passes its ``GL_RENDERER`` string in.

Rows are plain dicts. Every benchmark file has at least the columns of
:data:`BASE_COLUMNS` (``stage`` = atlas|render, ``shader``, ``config`` (a
readable string of the knob settings), ``error``, ``ms``, ``pareto`` = 1|0,
``renderer``) plus :data:`MACHINE_COLUMNS` (``cpu``, ``gpu``, ``date``), so the
machine is named in every file.

Pareto front (:func:`pareto_mask`): both ``error`` and ``ms`` are minimized. A
point is *dominated* when some other point is no worse in both and strictly
better in at least one; the front is every point that is not dominated.
Exact duplicates do not dominate each other, so all copies of a front point are
on the front. Rows with a non-finite error or time are never on the front and
dominate nothing.

Examples
--------
>>> rows = [{"config": "a", "error": 0.1, "ms": 5.0}, {"config": "b", "error": 0.2, "ms": 9.0},
...         {"config": "c", "error": 0.05, "ms": 20.0}]
>>> [r["pareto"] for r in mark_pareto(rows)]
[1, 0, 1]
"""
from __future__ import annotations

import csv
import datetime as dt
import io
import math
import os
import platform
import shutil
import subprocess
from pathlib import Path

import numpy as np

from hatchgen.io.atomic import atomic_write_bytes

__all__ = [
    "BASE_COLUMNS", "MACHINE_COLUMNS", "STAR", "cpu_name", "gpu_name", "machine_info", "pareto_mask",
    "mark_pareto", "format_cell", "csv_text", "write_csv", "markdown_table", "machine_header", "write_text", "results_stem",
    "plot_pareto", "growth_exponent",
]

BASE_COLUMNS = ("stage", "shader", "config", "error", "ms", "pareto", "renderer")
MACHINE_COLUMNS = ("cpu", "gpu", "date")
STAR = "★"


def cpu_name(cpuinfo: str | os.PathLike = "/proc/cpuinfo") -> str:
    """The CPU model: the first ``model name`` line of ``/proc/cpuinfo``, else :func:`platform.processor`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "cpuinfo"
    >>> _ = p.write_text("processor\\t: 0\\nmodel name\\t: Example CPU @ 3.0GHz\\n")
    >>> cpu_name(p)
    'Example CPU @ 3.0GHz'
    """
    try:
        for line in Path(cpuinfo).read_text(errors="replace").splitlines():
            if line.lower().startswith("model name") and ":" in line:
                return " ".join(line.split(":", 1)[1].split())
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def gpu_name(*, timeout: float = 5.0) -> str:
    """GPU name(s) from ``nvidia-smi`` (joined with ``"; "``), or ``'none'`` without one.

    Examples
    --------
    >>> isinstance(gpu_name(), str)
    True
    """
    exe = shutil.which("nvidia-smi")
    if exe is None:
        return "none"
    try:
        res = subprocess.run([exe, "--query-gpu=name", "--format=csv,noheader"], capture_output=True,
                             text=True, timeout=timeout, check=False)
    except (OSError, subprocess.SubprocessError):
        return "none"
    names = [" ".join(n.split()) for n in res.stdout.splitlines() if n.strip()]
    return "; ".join(names) if res.returncode == 0 and names else "none"


def machine_info(*, gl_renderer: str = "n/a", date: str | None = None) -> dict:
    """What every benchmark file names: date, CPU, GPU, GL renderer, cores, load, Python.

    Parameters
    ----------
    gl_renderer : str
        The ``GL_RENDERER`` string of the context used, or ``'n/a'`` (atlas-only).
    date : str, optional
        ISO date; default today.

    Examples
    --------
    >>> info = machine_info(date="2026-01-02")
    >>> info["renderer"], info["date"], sorted(info)[:3]
    ('n/a', '2026-01-02', ['cores', 'cpu', 'date'])
    """
    try:
        load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "n/a"
    return {
        "date": date or dt.date.today().isoformat(),
        "cpu": cpu_name(),
        "gpu": gpu_name(),
        "renderer": str(gl_renderer) if gl_renderer else "n/a",
        "cores": os.cpu_count() or 0,
        "load": load,
        "python": platform.python_version(),
    }


def pareto_mask(error, ms) -> np.ndarray:
    """Which points are on the Pareto front of minimizing both ``error`` and ``ms``.

    Parameters
    ----------
    error, ms : array_like of float, same length

    Returns
    -------
    ndarray of bool
        True where no other point is <= in both and < in one (duplicates all kept;
        NaN/inf points excluded).

    Examples
    --------
    >>> pareto_mask([1, 2, 1, 3], [3, 1, 3, 0.5]).tolist()
    [True, True, True, True]
    >>> pareto_mask([1, 2, 1.5], [1, 2, 1]).tolist()
    [True, False, False]
    """
    e = np.asarray(error, dtype=np.float64).ravel()
    t = np.asarray(ms, dtype=np.float64).ravel()
    if e.shape != t.shape:
        raise ValueError(f"error and ms differ in length: {e.size} vs {t.size}")
    ok = np.isfinite(e) & np.isfinite(t)
    front = np.zeros(e.size, dtype=bool)
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return front
    ee, tt = e[idx], t[idx]
    no_worse = (ee[None, :] <= ee[:, None]) & (tt[None, :] <= tt[:, None])  # [i, j]: j no worse than i
    better = (ee[None, :] < ee[:, None]) | (tt[None, :] < tt[:, None])
    dominated = (no_worse & better).any(axis=1)
    front[idx] = ~dominated
    return front


def mark_pareto(rows, *, group_key: str | None = None, error_key: str = "error", ms_key: str = "ms") -> list:
    """Copies of ``rows`` with ``pareto`` = 1|0, the front taken within each ``group_key`` value (or over all).

    Examples
    --------
    >>> rows = [{"g": "x", "error": 1, "ms": 1}, {"g": "x", "error": 2, "ms": 2}, {"g": "y", "error": 2, "ms": 2}]
    >>> [r["pareto"] for r in mark_pareto(rows, group_key="g")], [r["pareto"] for r in mark_pareto(rows)]
    ([1, 0, 1], [1, 0, 0])
    """
    out = [dict(r) for r in rows]
    groups: dict = {}
    for i, r in enumerate(out):
        groups.setdefault(r.get(group_key) if group_key else None, []).append(i)
    for members in groups.values():
        mask = pareto_mask([out[i][error_key] for i in members], [out[i][ms_key] for i in members])
        for i, on in zip(members, mask):
            out[i]["pareto"] = int(on)
    return out


def format_cell(value) -> str:
    """One cell as text: floats with 4 significant digits (fixed, so files are stable), None as ''.

    Examples
    --------
    >>> format_cell(0.000123456), format_cell(1234.5678), format_cell(True), format_cell(None), format_cell(3)
    ('0.0001235', '1235', '1', '', '3')
    """
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.4g}"
    return str(value)


def csv_text(rows, columns) -> str:
    """CSV of ``rows`` restricted to ``columns`` (header first, '\\n' line ends).

    Examples
    --------
    >>> print(csv_text([{"config": "a b", "error": 0.5, "ms": 2.0}], ["config", "error", "ms"]), end="")
    config,error,ms
    a b,0.5,2
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(columns))
    for r in rows:
        w.writerow([format_cell(r.get(c)) for c in columns])
    return buf.getvalue()


def write_text(path, text: str) -> Path:
    """Write UTF-8 ``text`` atomically (temporary file + rename); create the parent directory."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write_bytes(path, text.encode("utf-8"))


def results_stem(name: str, *, date: str, label: str = "") -> str:
    """The file stem of a dated results file: ``name_date``, then ``-label`` for a second run on one date.

    Examples
    --------
    >>> results_stem("crawl", date="2026-12-15"), results_stem("crawl", date="2026-12-15", label="2deg")
    ('crawl_2026-12-15', 'crawl_2026-12-15-2deg')
    """
    return f"{name}_{date}" + (f"-{label}" if label else "")


def write_csv(path, rows, *, columns) -> Path:
    """Write :func:`csv_text` of ``rows`` atomically to ``path``."""
    return write_text(path, csv_text(rows, columns))


def _md_escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def machine_header(info: dict, *, title: str = "", notes=()) -> str:
    """Markdown heading + bullet list naming date, GL renderer, CPU, GPU, cores, load, and ``notes``.

    Examples
    --------
    >>> print(machine_header({"date": "2026-01-02", "cpu": "X", "gpu": "none", "renderer": "n/a"}, title="T"))
    # T
    <BLANKLINE>
    - date: 2026-01-02
    - GL_RENDERER: `n/a`
    - CPU: X
    - GPU: none
    """
    lines = [f"# {title}", ""] if title else []
    lines.append(f"- date: {info.get('date', '')}")
    lines.append(f"- GL_RENDERER: `{info.get('renderer', 'n/a')}`")
    lines.append(f"- CPU: {info.get('cpu', '')}")
    lines.append(f"- GPU: {info.get('gpu', 'none')}")
    if "cores" in info:
        lines.append(f"- cores: {info['cores']}; load average at start (1, 5, 15 min): {info.get('load', 'n/a')}")
    lines.extend(f"- {n}" for n in notes)
    return "\n".join(lines)


def markdown_table(rows, *, columns, headers=None, star: str = STAR) -> str:
    """A Markdown table of ``rows``; the first column marks Pareto rows (``pareto`` = 1) with ``star``.

    Examples
    --------
    >>> print(markdown_table([{"config": "a", "ms": 1.0, "pareto": 1}, {"config": "b", "ms": 2.5, "pareto": 0}],
    ...                      columns=["config", "ms"]))
    | front | config | ms |
    |---|---|---|
    | ★ | a | 1 |
    |  | b | 2.5 |
    """
    headers = list(headers or columns)
    if len(headers) != len(columns):
        raise ValueError("headers and columns differ in length")
    lines = ["| front | " + " | ".join(_md_escape(h) for h in headers) + " |",
             "|" + "---|" * (len(columns) + 1)]
    for r in rows:
        mark = star if int(r.get("pareto", 0) or 0) == 1 else ""
        cells = [_md_escape(format_cell(r.get(c))) for c in columns]
        lines.append(f"| {mark} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot_pareto(path, rows, *, group_key: str | None = None, title: str = "", error_key: str = "error",
                ms_key: str = "ms", xlabel: str = "time (ms, log scale)", ylabel: str = "error",
                label_key: str | None = "config") -> Path:
    """Scatter of error against ms (log x); each group's Pareto rows joined by a line and labelled.

    Written atomically as PNG (no timestamp metadata). matplotlib is imported here, Agg backend.
    """
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    groups: dict = {}
    for r in rows:
        groups.setdefault(r.get(group_key) if group_key else "all", []).append(r)
    fig, ax = plt.subplots(figsize=(9, 6), dpi=100)
    for k, (name, members) in enumerate(groups.items()):
        color = f"C{k % 10}"
        t = np.array([float(r[ms_key]) for r in members])
        e = np.array([float(r[error_key]) for r in members])
        on = np.array([int(r.get("pareto", 0) or 0) == 1 for r in members])
        ax.scatter(t[~on], e[~on], s=18, color=color, alpha=0.35, linewidths=0)
        ax.scatter(t[on], e[on], s=46, color=color, edgecolors="black", linewidths=0.8, zorder=3,
                   label=f"{name} (front)" if group_key else "Pareto front")
        order = np.argsort(t[on], kind="stable")
        ax.step(t[on][order], e[on][order], where="post", color=color, linewidth=1.2, zorder=2)
        if label_key:
            for r, x, y in zip([m for m, o in zip(members, on) if o], t[on], e[on]):
                text = str(r.get(label_key, ""))
                if group_key and text.startswith(f"{name} "):
                    text = text[len(name) + 1:]
                ax.annotate(text, (x, y), xytext=(4, 3), textcoords="offset points", fontsize=6.5, color=color)
    ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.25)
    if title:
        ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write_bytes(path, buf.getvalue())


def growth_exponent(x, y) -> float:
    """Least-squares slope of log(y) against log(x): ``y ∝ x**k`` gives ``k``.

    Examples
    --------
    >>> round(growth_exponent([1, 2, 4, 8], [3, 12, 48, 192]), 6)
    2.0
    """
    x = np.asarray(x, dtype=np.float64).ravel()
    y = np.asarray(y, dtype=np.float64).ravel()
    if x.size < 2 or x.shape != y.shape or not (np.isfinite(x).all() and np.isfinite(y).all()
                                                and (x > 0).all() and (y > 0).all()):
        raise ValueError("growth_exponent needs >= 2 pairs of positive finite values")
    lx, ly = np.log(x), np.log(y)
    return float(np.polyfit(lx, ly, 1)[0])
