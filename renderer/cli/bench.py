"""``hatchrender bench``: rendering accuracy versus time: CSV + Markdown + Pareto plot."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, out_dir_callback

__all__ = ["bench", "run_bench", "write_results"]

SWEEP_COLUMNS = ["config", "aa", "error", "edge_error", "flicker", "ref_error", "ms", "readback_ms", "gpu_ms"]
TIME_COLUMNS = ["config", "ms", "readback_ms", "total_ms", "fps", "gpu_ms"]
AA_COLUMNS = ["section", "shader", "case", "config", "aa", "size", "frames", "ms", "readback_ms", "total_ms",
              "vs_msaa4_total", "gpu_ms", "error", "edge_error", "flicker", "excess_flicker", "renderer", "cpu", "gpu",
              "date"]
NORMAL_COLUMNS = ["x", "config", "ms", "cpu_ms", "build_ms", "build_cpu_ms", "with_normals_ms", "with_normals_cpu_ms",
                  "view_ms"]


def _table(rows, columns) -> str:
    from hatchgen.benchkit import format_cell

    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(format_cell(r.get(c)).replace("|", "\\|") for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def _log(message: str) -> None:
    print(f"hatchrender bench: {message}", file=sys.stderr, flush=True)


def run_bench(*, quick: bool, headline_size=(1024, 1024), peer: bool = True, frames=None, log=_log) -> dict:
    """Run the sweep, the done-when figures and (full run) scaling and effect cost; return rows and notes."""
    from hatchgen.benchkit import growth_exponent, machine_info
    from renderer.bench import aa as ba
    from renderer.bench import costs as rc
    from renderer.bench import sweep as rb
    from renderer.gpu.pipeline import Renderer

    with Renderer() as renderer:
        info = machine_info(gl_renderer=renderer.ctx.info["GL_RENDERER"])
        frames = frames or (5 if quick else 9)
        log(f"{info['renderer']} | CPU {info['cpu']} | GPU {info['gpu']}")
        scenes = rb.sweep_scenes(quick=quick)
        rows = rb.run_sweep(renderer, scenes, frames=frames, turntable_frames=4 if quick else 8, info=info, log=log)
        head_rows, notes = rc.headline(renderer, size=headline_size, frames=frames, peer=peer, log=log)
        aa_rows = anti_aliasing(renderer, size=headline_size, frames=frames, log=log)
        peer_aa = None
        if peer:
            try:
                peer_aa = ba.peer_rounds(renderer, size=headline_size, frames=frames, log=log)
            except RuntimeError as exc:
                log(f"pyrender rounds: not available here ({exc})")
        notes = notes + ba.aa_notes([r for r in aa_rows if r["section"] == "aa"], peer_aa)
        out = {"info": info, "rows": rows, "headline": head_rows, "aa": aa_rows, "notes": notes, "quick": quick,
               "frames": frames}
        if not quick:
            log("scaling: triangles")
            scene = rb.base_scene(size=512, samples=4)
            tri = rc.triangle_scaling(renderer, scene, frames=3)
            log("scaling: pixels")
            pix = rc.pixel_scaling(renderer, scene, frames=3)
            exps = {"triangles (all)": growth_exponent([r["x"] for r in tri], [r["ms"] for r in tri]),
                    "triangles (>= 100k)": growth_exponent([r["x"] for r in tri if r["x"] >= 9e4],
                                                           [r["ms"] for r in tri if r["x"] >= 9e4]),
                    "pixels (all)": growth_exponent([r["x"] for r in pix], [r["ms"] for r in pix]),
                    "pixels (>= 1024²)": growth_exponent([r["x"] for r in pix if r["x"] >= 2**20],
                                                         [r["ms"] for r in pix if r["x"] >= 2**20])}
            log("scaling: normal split")
            out["normals"] = rc.normal_split_scaling()
            log("effect cost")
            out.update(scaling=tri + pix, exponents=exps,
                       effects=rc.effect_cost(renderer, rb.base_scene(size=1024, samples=4), frames=frames))
        return out


def anti_aliasing(renderer, *, size, frames: int, log=_log) -> list:
    """Edge AA against MSAA 4 and none at ``size`` (3 shaders), turntable flicker (24 frames, 512²), thin cases."""
    from renderer.bench import aa as ba
    from renderer.bench import sweep as rb
    from renderer.bench.edges import EdgeTruths

    truths, edges = rb.Truths(renderer), EdgeTruths(renderer)
    rows = ba.aa_comparison(renderer, truths, edges, size=size, frames=frames, log=log)
    rows += ba.aa_flicker(renderer, truths, size=512, frames=24, log=log)
    return rows + ba.thin_comparison(renderer, truths, edges, size=512, frames=frames, log=log)


def write_results(result: dict, out_dir, *, name: str) -> list:
    """DIR/<name>.csv, .md, .png (+ _headline.csv, and in a full run _scaling.csv, _effects.csv)."""
    from hatchgen.benchkit import machine_header, markdown_table, plot_pareto, write_csv, write_text
    from renderer.bench import sweep as rb

    out_dir, info = Path(out_dir), result["info"]
    machine = {c: info[c] for c in ("renderer", "cpu", "gpu", "date")}
    paths = [write_csv(out_dir / f"{name}.csv", result["rows"], columns=rb.COLUMNS)]
    paths.append(write_csv(out_dir / f"{name}_headline.csv", [{**r, **machine} for r in result["headline"]],
                           columns=["section", *TIME_COLUMNS, "samples", *machine]))
    mode = "quick" if result["quick"] else "full"
    notes = [f"{mode} run: medians of {result['frames']} frames after 2 warm-up frames, rounds interleaved; "
             "teapot (tessellation 12), camera r = 3.2, uv scale 2, crosshatch atlas 512, 5 tones",
             "error: mean |frame − ground truth| in [0, 1] over covered pixels; ground truth = array mode, blend, "
             "aniso16, per-fragment lighting, 4x4 supersampled and area-downsampled; ref_error (Phong rows): "
             "against the float64 reference shading from the G-buffer",
             "edge_error: the same mean over pixels within 2 px of a geometric edge of the scene (depth discontinuity, "
             "normal change above the crease angle, part boundary; found in a G-buffer at up to 4x the size); "
             "aa: the anti-aliasing method (msaa samples=N, edge crease=angle, none)",
             f"flicker: excess mean |Δ 8x8-windowed brightness| between frames of a {rb.DEGREES_PER_FRAME:g}°/frame "
             "turntable, against the ground-truth turntable",
             "ms: one frame bounded by ctx.finish(); readback_ms: RGB8 glReadPixels timed apart; gpu_ms: GL timer "
             "query (real GPUs only); ★ = Pareto front (error, ms) within each shader",
             "the machine may be shared with other processes: timings are noisy"]
    md = [machine_header(info, title=f"Render benchmark: accuracy versus time ({mode})", notes=notes), "",
          "## Accuracy versus time", "", markdown_table(result["rows"], columns=SWEEP_COLUMNS), "",
          "## Done-when figures", "", _table(result["headline"], TIME_COLUMNS), ""]
    md += [f"- {n}" for n in result["notes"]]
    if result.get("aa"):
        aa = result["aa"]
        paths.append(write_csv(out_dir / f"{name}_aa.csv", [{**r, **machine} for r in aa], columns=AA_COLUMNS))
        md += ["", "## Anti-aliasing: edge AA vs MSAA 4 (modules renderer.bench.aa, renderer.bench.edges)", "",
               _table([r for r in aa if r["section"] == "aa"], ["config", "aa", "ms", "readback_ms", "total_ms",
                                                                "vs_msaa4_total", "error", "edge_error", "gpu_ms"]),
               "", "Turntable flicker (2°/frame):", "",
               _table([r for r in aa if r["section"] == "flicker"],
                      ["shader", "aa", "frames", "size", "flicker", "excess_flicker"]),
               "", "Thin features:", "",
               _table([r for r in aa if r["section"] == "thin"], ["case", "aa", "size", "total_ms", "error", "edge_error"])]
    if "scaling" in result:
        sc = [{**r, **machine} for r in result["scaling"]]
        paths.append(write_csv(out_dir / f"{name}_scaling.csv", sc,
                               columns=["section", "x", "config", "ms", "readback_ms", "gpu_ms", *machine]))
        ef = [{**r, **machine} for r in result["effects"]]
        paths.append(write_csv(out_dir / f"{name}_effects.csv", ef,
                               columns=["section", "config", "effects", "ms", "vs_all_on", "readback_ms", "gpu_ms",
                                        *machine]))
        md += ["", "## Scaling (penink array trilinear blend msaa4; triangles: UV spheres at 512², pixels: teapot)", "",
               _table(result["scaling"], ["section", "x", "ms", "readback_ms", "gpu_ms"]), "",
               "Measured growth exponents (least-squares slope of log ms against log x):", ""]
        md += [f"- {k}: {v:.2f}" for k, v in result["exponents"].items()]
        if "normals" in result:
            nr = [{**r, **machine} for r in result["normals"]]
            paths.append(write_csv(out_dir / f"{name}_normals.csv", nr, columns=["section", *NORMAL_COLUMNS, *machine]))
            md += ["", "## One-off cost of the crease-aware normals (CPU, UV spheres; renderer.bench.costs)", "",
                   _table(result["normals"], NORMAL_COLUMNS)]
        md += ["", "## Effect cost (teapot penink 1024², msaa4; one effect off at a time)", "",
               _table(result["effects"], ["config", "effects", "ms", "vs_all_on", "readback_ms", "gpu_ms"])]
    paths.append(write_text(out_dir / f"{name}.md", "\n".join(md) + "\n"))
    title = f"render accuracy vs time ({mode}) | {info['renderer']} | CPU {info['cpu']} | GPU {info['gpu']} | {info['date']}"
    paths.append(plot_pareto(out_dir / f"{name}.png", result["rows"], group_key="shader", title=title,
                             ylabel="error (mean |frame − ground truth|)", xlabel="ms per frame (log scale)"))
    return paths


@click.command("bench", cls=Command, epilog=f"""\b
Examples:
  hatchrender bench --quick                 # 21 configurations at 256², about 1-2 min on 2 cores
  hatchrender bench --out bench/results     # full: sizes to 2048², scaling, effect cost
  hatchrender bench --quick --no-peer --headline-size 1920x1080

\b
Writes DIR/render_bench.csv, .md, .png, _headline.csv, _aa.csv (+ _scaling.csv, _effects.csv in
a full run; render_bench_quick.* with --quick); prints their paths on stdout, one per
line, and the Markdown table on stderr. The pyrender peer row needs pyrender:
make bench-peer installs it (the bench extra, then pip install --no-deps pyrender==0.1.45).
Definitions of error, flicker and time: python -m pydoc renderer.bench.sweep
{EXIT_WRITTEN}""")
@click.option("--quick", is_flag=True, help="256² sweep and done-when figures only (full adds sizes to 2048², scaling, effects).")
@click.option("--out", "out_dir", default="bench/results", type=click.Path(file_okay=False), callback=out_dir_callback,
              help="Output folder (created if needed); the result files go inside it.")
@click.option("--name", default=None, show_default="render_bench, or render_bench_quick", help="File name stem.")
@click.option("--headline-size", default="1024x1024", metavar="WxH", help="Frame size of the done-when figures.")
@click.option("--no-peer", is_flag=True, help="Skip the pyrender peer row.")
@click.option("--frames", type=click.IntRange(1, 1000), default=None, show_default="per configuration, see pydoc",
              help="Timed frames per configuration.")
def bench(quick, out_dir, name, headline_size, no_peer, frames):
    """Sweep filtering, MSAA, lighting, tone blending, seed/array mode and render size;
    measure error against a supersampled ground truth, turntable flicker and frame time
    of each configuration in one run; mark the Pareto front."""
    from hatchgen.benchkit import markdown_table
    from renderer.cli.helpers import parse_size

    size = tuple(parse_size(headline_size))
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    result = run_bench(quick=quick, headline_size=size, peer=not no_peer, frames=frames)
    paths = write_results(result, out_dir, name=name or ("render_bench_quick" if quick else "render_bench"))
    click.echo(markdown_table(result["rows"], columns=SWEEP_COLUMNS), err=True)
    for note in result["notes"]:
        click.echo(note, err=True)
    for p in paths:
        click.echo(str(p))
