"""Issue 16 figures: stroke scale, stroke-orientation seams, tone curves and turntable flicker per mesh and mapping.

Meshes (renderer.meshes.shapes): the reference sphere, the sphere with uv x 0.05 / x 20 / stretched /
a colour-texture-style atlas, the displaced blob and the torus knot (no uv), and the uv-mapped teapot.
Mappings: the default (``mapping = "seamless"``: renderer.meshes.seamless, a per-mesh parameterization),
the object mapping (the earlier default: projections, strokes along the height level sets, mip level from
the depth), the same with ``mapping_level = "screen"`` (the GPU's level), with ``stroke_orientation =
"axes"`` (each projection's own axes), with ``stroke_orientation = "drawn"`` (the atlas as drawn, mirrored
by the side faced), ``direction = "surface"``, and ``mapping = "uv"`` (the mesh's uv; the box projection for meshes without uv); for
the flicker also the stroke-free Phong render (``shader = "basic"``: how much of the flicker is the
geometry moving). Default settings at ``--size`` (768²) for scale and seams
(renderer.measure.stroke_metrics); the tone-curve scene (renderer.measure.compare.tone_scene, 512²) for
the tone curves; 24-frame turntables at 512² for the plain flicker (renderer.measure.turntable.flicker)
and the motion-compensated one (renderer.measure.crawl.compensated_flicker). Writes
``bench/results/anymesh_<date>.md`` and ``.csv`` with the date, the GL_RENDERER string and the CPU name.

    python bench/bench_anymesh.py [--size 768] [--flicker-frames 24] [--out bench/results] [--label NAME]
"""
from __future__ import annotations

import argparse
import csv
import datetime as dt
import io
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from hatchgen.benchkit import cpu_name, results_stem  # noqa: E402

MAPPINGS = {"seamless (default)": {}, "object": {"mapping": "object"},
            "object, screen level": {"mapping": "object", "mapping_level": "screen"},
            "object, axes": {"mapping": "object", "stroke_orientation": "axes"},
            "object, drawn": {"mapping": "object", "stroke_orientation": "drawn"},
            "surface": {"direction": "surface"}, "uv / box": {"mapping": "uv"}}
PHONG = "phong (no strokes)"


def test_meshes() -> dict:
    from renderer.meshes import load_mesh, sphere
    from renderer.meshes.shapes import blob, sphere_with_uv, torus_knot

    return {"reference sphere": sphere(96), "sphere uv x0.05": sphere_with_uv("small"),
            "sphere uv x20": sphere_with_uv("large"), "sphere stretched uv": sphere_with_uv("stretched"),
            "sphere atlas uv": sphere_with_uv("atlas"), "blob (no uv)": blob(6), "torus knot (no uv)": torus_knot(),
            "teapot": load_mesh("teapot", tessellation=12)}


def turntable_flicker(renderer, mesh, style: dict, *, frames: int) -> dict:
    """Plain and motion-compensated flicker of a ``frames``-frame turntable at 512²."""
    from renderer.measure.crawl import compensated_flicker, turntable_geometry
    from renderer.measure.turntable import flicker
    from renderer.scene import parse_scene

    turn = parse_scene({"output": {"size": [512, 512]}, "style": style})
    images, positions, masks, vps = zip(*turntable_geometry(renderer, turn, frames=frames, mesh=mesh))
    return {"flicker": flicker(list(images)), "compensated": compensated_flicker(images, positions, masks, vps)}


def measure(renderer, mesh, style: dict, *, size: int, flicker_frames: int) -> dict:
    from hatchgen.pixels import brightness
    from hatchgen.presets import load_atlas
    from renderer.measure import stroke_metrics as sm
    from renderer.measure import tonecurve as tc
    from renderer.measure.compare import tone_scene
    from renderer.scene import parse_scene

    s = parse_scene({"output": {"size": [size, size]}, "style": style})
    image, g = brightness(renderer.render(s, mesh=mesh)), renderer.gbuffer(s, mesh=mesh)
    scale = sm.stroke_scale(image, g["mask"], g["lighting"])
    seam = sm.seam_share(image, g["mask"], lighting=g["lighting"], normal=g["normal"], position=g["position"],
                         eye=g["eye"])
    ts = tone_scene(overrides={f"style.{k}": v for k, v in style.items()})
    st = ts.style
    atlas = load_atlas(st.atlas, size=st.atlas_size, tones=st.tones, mips=st.mips, seed=st.atlas_seed)
    gt = renderer.gbuffer(ts, mesh=mesh)
    window = tc.stroke_window(atlas.levels[0], atlas.darkness()[:, 0], gt["uv"], gt["mask"])
    curve = tc.tone_curve(gt["lighting"], brightness(renderer.render(ts, mesh=mesh)), gt["mask"], window=window)
    row = {"width_px": scale["width"], "period_px": scale["period"], "seam_share": seam["seam_share"],
           "spearman": curve["spearman"], "reversal": curve["reversal"], "flicker": float("nan"),
           "compensated": float("nan")}
    if flicker_frames:
        row.update(turntable_flicker(renderer, mesh, style, frames=flicker_frames))
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=768)
    ap.add_argument("--flicker-frames", type=int, default=24)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--label", default="", help="appended to the file name (a second run on one date)")
    ap.add_argument("--only", default="", help="only the mappings whose name contains this text")
    args = ap.parse_args(argv)
    from renderer.gpu.pipeline import Renderer

    from renderer.scene.shaders import SHADER

    rows = []
    with Renderer() as renderer:
        gl = renderer.ctx.info["GL_RENDERER"]
        for name, mesh in test_meshes().items():
            variant = name.startswith("sphere ")   # the sphere variants differ only in uv
            for mapping, style in MAPPINGS.items():
                if args.only not in mapping:
                    continue
                if variant and mapping in ("surface", "object, axes", "object, screen level", "object, drawn"):
                    continue
                row = {"mesh": name, "mapping": mapping, **measure(renderer, mesh, style, size=args.size,
                                                                   flicker_frames=args.flicker_frames)}
                rows.append(row)
                print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()),
                      file=sys.stderr, flush=True)
            if args.flicker_frames and not variant and args.only in PHONG:
                nan = float("nan")
                rows.append({"mesh": name, "mapping": PHONG, "width_px": nan, "period_px": nan, "seam_share": nan,
                             "spearman": nan, "reversal": nan,
                             **turntable_flicker(renderer, mesh, {"shader": SHADER.basic}, frames=args.flicker_frames)})
    ref = {r["mapping"]: r for r in rows if r["mesh"] == "reference sphere" and r["mapping"] != PHONG}
    for r in rows:
        base = ref.get(r["mapping"], ref.get("seamless (default)", next(iter(ref.values()))))
        r["width_vs_ref"] = r["width_px"] / base["width_px"]
        r["period_vs_ref"] = r["period_px"] / base["period_px"]
    date = dt.date.today().isoformat()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from hatchgen.io.atomic import atomic_write_bytes

    buf = io.StringIO()
    fields = ["date", "renderer", "cpu", *rows[0].keys()]
    writer = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({"date": date, "renderer": gl, "cpu": cpu_name(),
                         **{k: (round(v, 5) if isinstance(v, float) else v) for k, v in r.items()}})
    stem = results_stem("anymesh", date=date, label=args.label)
    atomic_write_bytes(out / f"{stem}.csv", buf.getvalue().encode())
    lines = [f"# Issue 16: stroke scale, seams, tone and flicker per mesh and mapping, {date}", "",
             f"- GL_RENDERER: `{gl}`", f"- CPU: {cpu_name()}",
             f"- scale and seams: default settings at {args.size}² (renderer.measure.stroke_metrics); tone: the "
             f"tone-curve scene at 512²; "
             + (f"flicker: {args.flicker_frames}-frame turntable at 512², plain (renderer.measure.turntable."
                "flicker) and motion-compensated (renderer.measure.crawl)" if args.flicker_frames
                else "flicker: not measured (--flicker-frames 0)")
             + "; ratios against the reference sphere in the same mapping", "",
             "| mesh | mapping | stroke width px | × ref | ink-run period px | × ref | seam share % | Spearman "
             "| largest reversal | flicker | compensated flicker |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    def cell(v, fmt):
        return "" if v != v else format(v, fmt)

    for r in rows:
        lines.append(f"| {r['mesh']} | {r['mapping']} | {cell(r['width_px'], '.2f')} | {cell(r['width_vs_ref'], '.2f')} | "
                     f"{cell(r['period_px'], '.2f')} | {cell(r['period_vs_ref'], '.2f')} | "
                     f"{cell(100 * r['seam_share'], '.2f')} | {cell(r['spearman'], '.4f')} | "
                     f"{cell(r['reversal'], '.4f')} | {cell(r['flicker'], '.4f')} | {cell(r['compensated'], '.4f')} |")
    atomic_write_bytes(out / f"{stem}.md", ("\n".join(lines) + "\n").encode())
    print(f"wrote {out / stem}.md and .csv")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
