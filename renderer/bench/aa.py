"""Anti-aliasing in the render benchmark: the done-when comparison of the methods (edge AA, MSAA 4, none),
turntable flicker and thin-feature cases. Timing rules as in :mod:`renderer.bench.sweep`; ``edge_error``
and the ``aa`` label as in :mod:`renderer.bench.edges`.

Examples
--------
>>> [(shader, s.output.aa) for shader, s in aa_scenes(size=64, shaders=("toon",))]
[('toon', 'msaa'), ('toon', 'edge'), ('toon', 'none')]
"""
from __future__ import annotations

from renderer.bench.edges import aa_label
from renderer.bench.sweep import base_scene, image_error
from renderer.bench.timing import gl_frame, time_frames
from renderer.scene.shaders import SHADER

__all__ = ["aa_scenes", "aa_comparison", "aa_flicker", "thin_cases", "thin_comparison", "aa_notes", "peer_rounds"]


def aa_scenes(*, size, shaders=(SHADER.penink, SHADER.toon, SHADER.basic)) -> list:
    """``(shader, scene)`` per shader and method: MSAA 4, edge, none (the done-when comparison)."""
    out = []
    for shader in shaders:
        for aa, samples in (("msaa", 4), ("edge", 4), ("none", 0)):
            out.append((shader, base_scene(size=size, samples=samples, aa=aa, **{"style.shader": shader})))
    return out


def aa_comparison(renderer, truths, edge_truths, *, size, frames: int, mesh=None, log=None) -> list:
    """Rows per shader x method at ``size``: ms, readback, total, error, edge_error, and ratios to MSAA 4."""
    from renderer.bench.sweep import config_name

    pairs = aa_scenes(size=size)
    times = time_frames([gl_frame(renderer, s, mesh=mesh) for _, s in pairs], frames=frames)
    rows = []
    for (shader, scene), t in zip(pairs, times):
        image = renderer.render(scene, mesh=mesh)
        truth = truths.image(scene, mesh=mesh)
        row = {"section": "aa", "shader": shader, "config": config_name(scene), "aa": aa_label(scene),
               "size": "x".join(map(str, scene.output.size)),
               "samples": scene.output.samples, **t, "total_ms": t["ms"] + (t["readback_ms"] or 0.0),
               "error": image_error(image, truth, truths.mask(scene, mesh=mesh)),
               "edge_error": image_error(image, truth, edge_truths.mask(scene, mesh=mesh))}
        rows.append(row)
    for row in rows:
        ref = next(r for r in rows if r["shader"] == row["shader"] and r["aa"].startswith("msaa"))
        row["vs_msaa4_total"] = row["total_ms"] / ref["total_ms"]
        row["fps"] = 1e3 / row["ms"]
        if log:
            log(f"aa {row['config']}: total {row['total_ms']:.2f} ms ({row['vs_msaa4_total']:.2f}x msaa4) "
                f"error {row['error']:.4f} edge_error {row['edge_error']:.4f}")
    return rows


def aa_flicker(renderer, truths, *, size=512, frames: int = 24, degrees_per_frame: float = 2.0,
               shaders=(SHADER.penink, SHADER.toon, SHADER.basic), mesh=None, log=None) -> list:
    """Turntable flicker of MSAA 4 and edge AA per shader: ``flicker`` (raw) and ``excess_flicker`` (vs the truth)."""
    from renderer.bench.sweep import WINDOW
    from renderer.measure.turntable import excess_flicker, flicker, render_turntable

    rows = []
    degrees = degrees_per_frame * frames
    for shader, scene in aa_scenes(size=size, shaders=shaders):
        if scene.output.aa == "none":
            continue
        test = render_turntable(renderer, scene, frames=frames, degrees=degrees, mesh=mesh)
        truth = truths.turntable(scene, frames=frames, degrees=degrees, mesh=mesh)
        rows.append({"section": "flicker", "shader": shader, "aa": aa_label(scene), "frames": frames,
                     "size": f"{size}x{size}", "flicker": flicker(test, window=WINDOW),
                     "excess_flicker": excess_flicker(test, truth, window=WINDOW)})
        if log:
            log(f"flicker {shader} {rows[-1]['aa']}: {rows[-1]['flicker']:.5f} excess {rows[-1]['excess_flicker']:.5f}")
    return rows


def thin_cases(*, size=512) -> list:
    """``(case, scene, mesh or None)``: the wireframe teapot and a torus of minor radius 0.02, per AA method."""
    from renderer.meshes.primitives import torus

    ring = torus(major=1.0, minor=0.02, segments=96)
    out = []
    for aa, samples in (("msaa", 4), ("edge", 4), ("none", 0)):
        out.append(("wireframe teapot", base_scene(size=size, samples=samples, aa=aa, **{"style.shader": SHADER.wireframe}),
                    None))
        for shader in (SHADER.penink, SHADER.basic):
            out.append((f"{shader} torus minor 0.02",
                        base_scene(size=size, samples=samples, aa=aa, **{"style.shader": shader}), ring))
    return out


def thin_comparison(renderer, truths, edge_truths, *, size=512, frames: int = 5, log=None) -> list:
    """error, edge_error and time of the thin-feature cases (:func:`thin_cases`)."""
    cases = thin_cases(size=size)
    times = time_frames([gl_frame(renderer, s, mesh=m) for _, s, m in cases], frames=frames)
    rows = []
    for (case, scene, mesh), t in zip(cases, times):
        image = renderer.render(scene, mesh=mesh)
        truth = truths.image(scene, mesh=mesh)
        rows.append({"section": "thin", "case": case, "aa": aa_label(scene), "size": f"{size}x{size}", **t,
                     "total_ms": t["ms"] + (t["readback_ms"] or 0.0),
                     "error": image_error(image, truth, truths.mask(scene, mesh=mesh)),
                     "edge_error": image_error(image, truth, edge_truths.mask(scene, mesh=mesh))})
        if log:
            log(f"thin {case} {rows[-1]['aa']}: error {rows[-1]['error']:.4f} edge_error {rows[-1]['edge_error']:.4f}")
    return rows


def aa_notes(aa_rows, peer=None) -> list:
    """Done-when sentences: edge AA against MSAA 4 per shader, and (``peer``: :func:`peer_rounds`) pyrender."""
    notes = []
    for shader in dict.fromkeys(r["shader"] for r in aa_rows):
        msaa = next(r for r in aa_rows if r["shader"] == shader and r["aa"].startswith("msaa"))
        edge = next(r for r in aa_rows if r["shader"] == shader and r["aa"].startswith("edge"))
        notes.append(f"{shader} {edge['config'].split()[-1]}: edge AA {edge['total_ms']:.2f} ms with readback = "
                     f"{edge['total_ms'] / msaa['total_ms']:.2f}x MSAA 4 ({msaa['total_ms']:.2f} ms); error "
                     f"{edge['error']:.4f} vs {msaa['error']:.4f}; edge_error {edge['edge_error']:.4f} vs "
                     f"{msaa['edge_error']:.4f}")
    if peer:
        notes.append(f"pyrender {peer['version']} (msaa4, readback included) {peer['pyrender_ms']:.2f} ms / penink "
                     f"edge AA {peer['penink_edge_ms']:.2f} ms = {peer['ratio']:.2f}x (medians of rounds alternating "
                     "the two)")
    return notes


def peer_rounds(renderer, *, size, frames: int, rounds: int = 3, log=None) -> dict:
    """pyrender (MSAA 4, own process) against pen-and-ink edge AA, alternated round by round.

    Each round times ``frames`` frames of ours (readback included), then ``frames`` of pyrender;
    the ratio is of the medians over rounds, so load that drifts between the two hits both.
    Returns ``{"pyrender_ms", "penink_edge_ms", "ratio", "version"}`` or raises RuntimeError.
    """
    import statistics

    from renderer.bench.costs import peer_ms

    scene = base_scene(size=size, aa="edge")
    ours, theirs, version = [], [], "?"
    for k in range(rounds):
        t = time_frames([gl_frame(renderer, scene)], frames=frames)[0]
        ours.append(t["ms"] + (t["readback_ms"] or 0.0))
        p = peer_ms(size=scene.output.size, frames=frames)
        theirs.append(p["ms"])
        version = p["version"]
        if log:
            log(f"peer round {k + 1}/{rounds}: penink edge AA {ours[-1]:.2f} ms, pyrender {theirs[-1]:.2f} ms")
    a, b = statistics.median(theirs), statistics.median(ours)
    return {"pyrender_ms": a, "penink_edge_ms": b, "ratio": a / b, "version": version}
