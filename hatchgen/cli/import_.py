"""``hatchgen import``: a hand-drawn tone set -> calibrated, tileable atlas (same files as ``hatchgen atlas``)."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from hatchgen.cli.conventions import EXIT_WRITTEN, Command, out_dir_callback
from hatchgen.errors import InputError

__all__ = ["import_", "format_report", "parse_targets"]


def parse_targets(text):
    """``"0.05,0.2,0.4"`` -> (0.05, 0.2, 0.4); InputError naming --targets otherwise.

    Examples
    --------
    >>> parse_targets("0.1, 0.5")
    (0.1, 0.5)
    """
    if text is None:
        return None
    try:
        return tuple(float(x) for x in str(text).replace(" ", "").split(","))
    except ValueError:
        raise InputError(f"--targets: {text!r} is not a comma-separated list of numbers "
                         "(allowed: e.g. 0.04,0.2,0.4,0.6,0.78)") from None


def format_report(report: dict) -> str:
    """The import report as a few human-readable lines (for stderr)."""
    lines = [f"import {report['name']}: {len(report['sources'])} source images, {len(report['tones'])} tones, "
             f"{report['size']}×{report['size']}"]
    if not report["order_was_monotone"]:
        lines.append("  order: input was not lightest-to-darkest; used " + ", ".join(report["order"]))
    for item in _scan_lines(report.get("scan") or {}):
        lines.append(item)
    if report["resampled"]:
        r = report["resampled"]
        lines.append(f"  resampled {r['from'][0]}×{r['from'][1]} -> {r['to'][0]}×{r['to'][1]} ({r['filter']})")
    lines.append("  tone  source            target  before -> after   seam before -> after   gradient before -> after")
    for t in report["tones"]:
        lv = t.get("level")
        lines.append(f"  {t['tone']:>4}  {t['source'][:16]:<16}  {t['target']:.3f}   {t['darkness_before']:.3f} -> "
                     f"{t['darkness_after']:.3f}   {t['seam_ratio_before']:.2f} -> {t['seam_ratio_after']:.2f}"
                     + (f"            {lv['gradient_before']:.3f} -> {lv['gradient_after']:.3f}" if lv else "")
                     + ("  (made tileable)" if t["seam_fixed"] else ""))
    lines.append(f"  nesting loss {report['nesting_loss_before']:.4f} -> {report['nesting_loss_after']:.4f}")
    lines.append("  tone drift per level: " + " ".join(f"{d:.4f}" for d in report["level_drift"]))
    for item in report["fixed"]:
        lines.append(f"  fixed: {item}")
    for item in report["notes"]:
        lines.append(f"  note: {item}")
    return "\n".join(lines)


def _scan_lines(scan: dict) -> list:
    """One line per scan clean-up step that ran."""
    lines = []
    ff, dk, cb = scan.get("flat_field", {}), scan.get("deskew", {}), scan.get("crop_border", {})
    if "paper_level" in ff:
        lines.append(f"  flat-field: paper {ff['paper_level']:.3f}, falloff " + " ".join(
            f"{100 * x:.1f}%" for x in ff["falloff"]) + " (divided out: " + " ".join(
            "y" if x else "-" for x in ff["flattened"]) + ")")
    if dk.get("enabled"):
        o = dk["orientation"]
        lines.append(f"  deskew: strokes at {o['skew']:+.2f}° (mod 90°, coherence {o['coherence']:.2f}), "
                     f"rotated {dk['rotation']:+.2f}°")
    if cb.get("enabled") or any(cb.get("squares", [])):
        lines.append("  crop: " + " ".join("-" if s is None else f"{s[2]}²@{s[0]},{s[1]}" for s in cb["squares"]))
    return lines


def _check_paths(sources, out_dir: Path, name: str):
    out_res = out_dir.resolve()
    outputs = {out_res / f"{name}.json", out_res / f"{name}_strip.png", out_res / f"{name}.ktx2"}
    for src in sources:
        p = Path(src).resolve()
        if p.is_dir() and p == out_res:
            raise InputError(f"--out: '{out_dir}' is a source folder (allowed: a different directory, the strip "
                             "written there would become a source next time)")
        if p in outputs or out_res / name in p.parents:
            raise InputError(f"--out: writing '{name}' to '{out_dir}' would overwrite the source '{src}'")


@click.command("import", cls=Command, epilog=f"""\b
Writes the same files as `hatchgen atlas` into the --out folder and prints the
atlas JSON's path on stdout, the report on stderr (--json: the report as one
JSON document on stdout instead, its "json" key the atlas JSON's path).
{EXIT_WRITTEN}""")
@click.argument("sources", nargs=-1, required=True, metavar="SOURCE...")
@click.option("--name", required=True, help="Atlas name (file stem of the outputs).")
@click.option("--tones", type=int, default=5, show_default=True, help="Number of tones in the atlas (2..32).")
@click.option("--split", type=int, default=None, show_default="no split",
              help="Cut one strip image into N equal tiles along its longer side.")
@click.option("--size", type=int, default=None, show_default="the power of two nearest the input",
              help="Side of level 0, a power of two 32..4096.")
@click.option("--targets", default=None, show_default="hatchgen.tam.default_targets",
              help="Comma-separated target darkness per tone.")
@click.option("--contrast-levels", is_flag=True, help="Re-stretch mip levels so strokes stay visible.")
@click.option("--nest/--no-nest", default=True, show_default=True,
              help="Composite each tone under the lighter one so ink never disappears in darker tones.")
@click.option("--seamless/--no-seamless", default=True, show_default=True,
              help="Make tiles tileable where the seam ratio is above 1.2.")
@click.option("--flat-field/--no-flat-field", default=True, show_default=True,
              help="Scans: divide out the paper's brightness field (grey paper, light falloff).")
@click.option("--deskew/--no-deskew", default=True, show_default=True,
              help="Scans: rotate the set so its strokes lie on the tile axes (or on --angle).")
@click.option("--crop-border/--no-crop-border", default=True, show_default=True,
              help="Scans: crop scan borders (blank frame, black lid strip) to the largest clean square.")
@click.option("--level/--no-level", default=True, show_default=True,
              help="Even out each tile's low-frequency darkness (no darker band at tile edges when tiled).")
@click.option("--angle", type=float, default=None, show_default="nearest 45°",
              help="Rotate the dominant strokes to this orientation in degrees (-90..90).")
@click.option("--crop", "crops", multiple=True, metavar="X,Y,W,H", show_default="no crop",
              help="Photos: cut this rectangle from each image first (once for all, or once per image).")
@click.option("--licence", default=None, show_default="none", help="Licence/provenance note stored in the atlas JSON.")
@click.option("--out", "out_dir", default="out/atlases", type=click.Path(file_okay=False), callback=out_dir_callback,
              help="Output folder (created if needed); the atlas's files go inside it.")
@click.option("--json", "as_json", is_flag=True, help="Print the report as one JSON document on stdout.")
def import_(sources, name, tones, split, size, targets, contrast_levels, nest, seamless, flat_field, deskew,
            crop_border, level, angle, crops, licence, out_dir, as_json):
    """Import a hand-drawn tone set (a folder, files, or one strip) as an atlas.

    Cleans up scans (flat-field, deskew, border crop; each step does nothing on
    a clean set), orders the images lightest to darkest, calibrates each tone onto its target
    darkness with a monotone tone curve that also levels the tile's low-frequency
    darkness (--no-level: one curve per tile), removes wrap-around seams, builds an
    area-filtered mip chain with darkness increasing at every level, and writes
    the same files as `hatchgen atlas`. Nothing is written unless every input is
    valid.

    \b
    Examples:
      hatchgen import scans/ --name pencil --size 256
      hatchgen import strip.png --split 6 --name mine --tones 5 --json
      hatchgen import t0.png t1.png t2.png --name three --tones 3 --targets 0.1,0.4,0.7
      hatchgen import photo0.jpg photo1.jpg --name ph --tones 2 --crop 120,80,900,900
    """
    from hatchgen.handdrawn import import_tones
    from hatchgen.io.png_json import check_name, dumps_json, jsonable, precheck_out_dir, write_atlas

    check_name(name, what="--name")
    out = precheck_out_dir(Path(out_dir), what="--out")
    _check_paths(sources, out, name)
    atlas, report = import_tones(list(sources), tones=tones, targets=parse_targets(targets), size=size,
                                 split=split, contrast_levels=contrast_levels, seamless=seamless, nested=nest,
                                 name=name, licence=licence, flat_field=flat_field, deskew=deskew,
                                 crop_border=crop_border, angle=angle, crops=list(crops) or None, level=level)
    json_path = write_atlas(atlas, out, name=name)
    report = dict(report, json=str(json_path))
    if as_json:
        sys.stdout.write(dumps_json(jsonable(report)).decode("utf-8"))
    else:
        click.echo(format_report(report), err=True)
        click.echo(str(json_path))
    return 0
