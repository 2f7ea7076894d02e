"""Atlas side of the accuracy-versus-time benchmark: sweep generation knobs, measure both in one run.

Knobs: atlas size (128..2048; quick: 128, 256, 512), mip mode (none, box,
strokes), supersampling (1, 2, 4), style. For each configuration:

time
    ``ms`` = median over ``repeats`` of the wall time (``time.perf_counter``) of
    one :func:`hatchgen.tam.make_atlas` call (5 tones, seed 0). Repeats run in
    interleaved rounds over all configurations, so load drift hits all alike;
    one untimed warm-up generation per style comes first.
accuracy
    measured with :func:`hatchgen.measure.measure_atlas` on the atlas *as a
    renderer samples it*: for ``mips=none`` the GPU builds the mip chain itself
    (``glGenerateMipmap``, a box filter), so the chain measured is
    :func:`hatchgen.mips.box_chain` of level 0 (its time is not counted: the
    driver pays it). Components, each its own column:

    - ``target_error``: max over tones of |darkness(level 0) − target|;
    - ``mip_drift_ge4``: max darkness change from level 0 over levels >= 4 px;
    - ``nesting_loss``: share of pixels losing ink in a darker tone (max);
    - ``crispness_l0``: crispness of level 0 (measure's definition);
    - ``crispness_seen``: mean crispness over the screen scales of
      :data:`SCREEN_SIDES` (8..2048 texels per tile): a scale the atlas has is its
      mip level of that side; a larger scale is level 0 magnified with bilinear
      filtering and wrap (what GL_LINEAR + GL_REPEAT shows), evaluated at a
      factor of at most 8 on a crop of at most 1024² output pixels (the mean
      converges quickly with the factor);
    - ``smear``: mean over those scales of max(0, 1 − crispness(scale) /
      crispness_l0): how much of level 0's ink/paper contrast is lost to a gray
      smear when the tile is minified (box mips) or magnified (too small an atlas).

    The scalar for the Pareto front::

        error = target_error + mip_drift_ge4 + nesting_loss + SMEAR_WEIGHT * smear

    with ``SMEAR_WEIGHT = 0.1``: the tone terms are darkness fractions (issue 2
    bounds them at 0.03 drift and 1 % nesting), and a 30 % smear weighs as much as
    the drift bound. Smear is relative to the atlas's own level 0, so stroke
    anti-aliasing (supersampling), which lowers crispness everywhere alike, is not
    penalized as blur; aliasing itself is not measured here (the render side's
    temporal flicker sees it), so supersampling shows only through the tone terms.

The Pareto front is taken per style (a user picks a style, then trades time
for accuracy): ``pareto`` = 1 on the front of its style.
"""
from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from hatchgen.atlas import STYLES, Atlas

__all__ = [
    "FULL_SIZES", "QUICK_SIZES", "MIP_MODES", "SUPERSAMPLES", "SCREEN_SIDES", "SMEAR_WEIGHT", "ATLAS_COLUMNS",
    "magnify", "seen_crispness", "atlas_accuracy", "config_name", "time_atlas", "run_atlas_sweep",
    "atlas_table", "write_atlas_results",
]

FULL_SIZES = (128, 256, 512, 1024, 2048)
QUICK_SIZES = (128, 256, 512)
MIP_MODES = ("none", "box", "strokes")
SUPERSAMPLES = (1, 2, 4)
SCREEN_SIDES = tuple(2 ** k for k in range(3, 12))  # 8 .. 2048 texels per tile on screen
SMEAR_WEIGHT = 0.1
MAX_MAGNIFY = 8
MAX_MAGNIFIED_SIDE = 1024

ATLAS_COLUMNS = (
    "stage", "shader", "config", "error", "ms", "pareto", "renderer",
    "style", "size", "mips", "supersample", "tones", "seed", "repeats", "ms_min", "ms_max",
    "target_error", "mip_drift_ge4", "nesting_loss", "crispness_l0", "crispness_seen", "smear", "monotone",
    "cpu", "gpu", "date",
)
TABLE_COLUMNS = ("config", "error", "ms", "target_error", "mip_drift_ge4", "nesting_loss", "crispness_seen",
                 "smear")


def magnify(tile: np.ndarray, factor: int) -> np.ndarray:
    """Bilinear magnification by an integer ``factor`` with wrap-around (GL_LINEAR + GL_REPEAT, texel centres).

    Examples
    --------
    >>> [float(v) for v in magnify(np.array([[0, 255], [0, 255]], np.uint8), 2)[0]]
    [63.75, 63.75, 191.25, 191.25]
    """
    a = np.asarray(tile, dtype=np.float32)
    factor = int(factor)
    if factor < 1:
        raise ValueError(f"factor must be >= 1, got {factor}")
    for axis in (0, 1):
        n = a.shape[axis]
        x = (np.arange(n * factor, dtype=np.float64) + 0.5) / factor - 0.5
        i0 = np.floor(x).astype(np.int64)
        w = (x - i0).astype(np.float32)
        lo, hi = np.take(a, i0 % n, axis=axis), np.take(a, (i0 + 1) % n, axis=axis)
        shape = [1, 1]
        shape[axis] = -1
        a = lo + (hi - lo) * w.reshape(shape)
    return a


def _crisp(tile):
    from hatchgen.measure import crispness

    return crispness(np.clip(tile, 0, 255))


def seen_crispness(atlas: Atlas, *, sides=SCREEN_SIDES, level_crispness=None) -> list:
    """Mean crispness over tones at each on-screen tile side (mip level, or magnified level 0).

    ``level_crispness`` (per level, as measure_atlas returns) saves re-measuring the levels.

    Examples
    --------
    >>> tiles = np.full((2, 8, 8), 255, np.uint8); tiles[1, :, ::2] = 0
    >>> from hatchgen.mips import box_chain
    >>> a = Atlas(levels=box_chain(tiles), style="bricks", targets=(0, .5), mips="box", seed=0)
    >>> [round(c, 2) for c in seen_crispness(a, sides=(4, 8, 16))]
    [0.0, 1.0, 0.5]
    """
    size = atlas.size
    out = []
    for side in sides:
        if side <= size:
            lv = int(round(np.log2(size / side)))
            if lv >= atlas.n_levels:
                out.append(None)
                continue
            if level_crispness is not None:
                out.append(level_crispness[lv])
                continue
            values = [_crisp(atlas.tile(t, lv)) for t in range(atlas.tones)]
        else:
            factor = side // size
            f_eff = min(factor, MAX_MAGNIFY)
            crop = max(1, min(size, MAX_MAGNIFIED_SIDE // f_eff))
            values = [_crisp(magnify(atlas.tile(t, 0)[:crop, :crop], f_eff)) for t in range(atlas.tones)]
        values = [v for v in values if v is not None]
        out.append(float(np.mean(values)) if values else None)
    return out


def atlas_accuracy(atlas: Atlas) -> dict:
    """Accuracy components and the scalar ``error`` of an atlas as a renderer sees it (module docstring).

    Examples
    --------
    >>> from hatchgen.tam import make_atlas
    >>> acc = atlas_accuracy(make_atlas("bricks", size=32, tones=3, mips="strokes"))
    >>> sorted(acc)[:4], acc["error"] >= acc["target_error"]
    (['crispness_l0', 'crispness_seen', 'error', 'mip_drift_ge4'], True)
    """
    from hatchgen.measure import measure_atlas
    from hatchgen.mips import box_chain

    seen_atlas = atlas
    if atlas.mips == "none" or atlas.n_levels == 1:
        seen_atlas = Atlas(levels=tuple(box_chain(atlas.levels[0])), style=atlas.style, targets=atlas.targets,
                           mips="box", seed=atlas.seed, name=atlas.name, params=atlas.params)
    m = measure_atlas(seen_atlas)
    crisp = seen_crispness(seen_atlas, level_crispness=m["crispness"])
    c0 = m["crispness"][0]
    valid = [c for c in crisp if c is not None]
    if c0 is None or c0 <= 0 or not valid:
        smear = 0.0
    else:
        smear = float(np.mean([max(0.0, 1.0 - c / c0) for c in valid]))
    acc = {
        "target_error": float(m["target_error"]),
        "mip_drift_ge4": float(m["mip_drift_ge4"]),
        "nesting_loss": float(m["nesting_loss"]),
        "crispness_l0": None if c0 is None else float(c0),
        "crispness_seen": float(np.mean(valid)) if valid else None,
        "smear": smear,
        "monotone": bool(m["monotone"]),
    }
    acc["error"] = acc["target_error"] + acc["mip_drift_ge4"] + acc["nesting_loss"] + SMEAR_WEIGHT * smear
    return acc


def config_name(style: str, *, size: int, mips: str, supersample: int) -> str:
    """The readable ``config`` string.

    Examples
    --------
    >>> config_name("crosshatch", size=512, mips="strokes", supersample=2)
    'crosshatch size=512 mips=strokes ss=2'
    """
    return f"{style} size={size} mips={mips} ss={supersample}"


def time_atlas(style: str, *, size: int, mips: str, supersample: int, tones: int = 5, seed: int = 0):
    """One timed :func:`hatchgen.tam.make_atlas` call: ``(seconds, atlas)``."""
    from hatchgen.tam import make_atlas

    t0 = time.perf_counter()
    atlas = make_atlas(style, size=size, tones=tones, mips=mips, seed=seed, supersample=supersample)
    return time.perf_counter() - t0, atlas


def _progress(total: int, enabled, desc: str):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="atlas", file=sys.stderr, leave=False)


def run_atlas_sweep(*, styles=STYLES, sizes=QUICK_SIZES, mips_modes=MIP_MODES, supersamples=SUPERSAMPLES,
                    repeats: int = 3, tones: int = 5, seed: int = 0, measure: bool = True, progress=None) -> list:
    """Time (and measure) every configuration; rows with ``ms`` (median), ``ms_min``, ``ms_max``, accuracy.

    Rounds interleave the configurations; accuracy comes from round 0's atlas
    (generation is deterministic). ``progress=None`` shows a bar only on a terminal.
    Rows have no ``pareto`` or machine columns yet (see :func:`write_atlas_results`).

    Examples
    --------
    >>> rows = run_atlas_sweep(styles=("bricks",), sizes=(32,), mips_modes=("box",), supersamples=(1,), repeats=1)
    >>> rows[0]["config"], rows[0]["ms"] > 0, rows[0]["stage"]
    ('bricks size=32 mips=box ss=1', True, 'atlas')
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    configs = [(st, sz, mp, ss) for st in styles for sz in sizes for mp in mips_modes for ss in supersamples]
    for st in dict.fromkeys(styles):  # warm-up: imports, allocator, caches
        time_atlas(st, size=min(sizes), mips="strokes", supersample=1, tones=tones, seed=seed)
    bar = _progress(len(configs) * repeats, progress, "atlas bench")
    times = [[] for _ in configs]
    acc = [None] * len(configs)
    try:
        for rnd in range(repeats):
            for i, (st, sz, mp, ss) in enumerate(configs):
                sec, atlas = time_atlas(st, size=sz, mips=mp, supersample=ss, tones=tones, seed=seed)
                times[i].append(sec * 1000.0)
                if rnd == 0 and measure:
                    acc[i] = atlas_accuracy(atlas)
                del atlas
                if bar is not None:
                    bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    rows = []
    for (st, sz, mp, ss), ms, a in zip(configs, times, acc):
        row = {"stage": "atlas", "shader": "-", "config": config_name(st, size=sz, mips=mp, supersample=ss),
               "style": st, "size": sz, "mips": mp, "supersample": ss, "tones": tones, "seed": seed,
               "repeats": repeats, "ms": statistics.median(ms), "ms_min": min(ms), "ms_max": max(ms)}
        if a is not None:
            row.update(a)
        rows.append(row)
    return rows


def atlas_table(rows) -> str:
    """Markdown table of the rows (sorted by style, then ms), Pareto rows starred."""
    from hatchgen.benchkit import markdown_table

    order = {s: i for i, s in enumerate(dict.fromkeys(r["style"] for r in rows))}
    rows = sorted(rows, key=lambda r: (order[r["style"]], r["ms"], r["error"]))
    return markdown_table(rows, columns=TABLE_COLUMNS,
                          headers=("config", "error", "ms", "target err", "mip drift ≥4px", "nesting loss",
                                   "crispness seen", "smear"))


def write_atlas_results(rows, out_dir, *, stem: str = "atlas_bench", info=None, title=None, notes=()) -> tuple:
    """Mark the per-style Pareto front, add machine columns, write ``stem``.csv/.md/.png in ``out_dir``.

    Returns ``(rows, markdown_text, paths)``.
    """
    from pathlib import Path

    from hatchgen.benchkit import machine_header, machine_info, mark_pareto, plot_pareto, write_csv, write_text

    info = info or machine_info()
    rows = mark_pareto(rows, group_key="style")
    for r in rows:
        r.update({"renderer": info["renderer"], "cpu": info["cpu"], "gpu": info["gpu"], "date": info["date"]})
    title = title or f"Atlas generation: accuracy versus time, {info['date']}"
    notes = [
        "time: median generation ms of hatchgen.tam.make_atlas (5 tones, seed 0) over "
        f"{rows[0]['repeats'] if rows else '?'} interleaved repeats (time.perf_counter)",
        f"error = target_error + mip_drift_ge4 + nesting_loss + {SMEAR_WEIGHT} × smear "
        "(definitions: python -m pydoc hatchgen.bench); mips=none is measured on the driver's box chain",
        f"{chr(9733)} = Pareto-optimal within its style (no other configuration of the style is both faster "
        "and more accurate)",
        *notes,
    ]
    text = machine_header(info, title=title, notes=notes) + "\n\n" + atlas_table(rows) + "\n"
    out = Path(out_dir)
    paths = {
        "csv": write_csv(out / f"{stem}.csv", rows, columns=ATLAS_COLUMNS),
        "md": write_text(out / f"{stem}.md", text),
        "png": plot_pareto(out / f"{stem}.png", rows, group_key="style",
                           title=f"{title}\nCPU: {info['cpu']}; GL: {info['renderer']}; GPU: {info['gpu']}",
                           xlabel="generation time (ms, log scale)",
                           ylabel=f"error = target + drift + nesting + {SMEAR_WEIGHT}·smear"),
    }
    return rows, text, paths
