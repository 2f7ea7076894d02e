"""The edge AA pass A/B: its own cost and the whole frame, variants of the pass alternated round by round in one process.

Each variant is a Renderer whose edge pass (:class:`renderer.gpu.aa_edge.EdgeResolve`) takes the variant's
options: constructor keywords (``prefilter``) or :meth:`~renderer.gpu.aa_edge.EdgeResolve.resolve` keywords
(``band``, ``sigma``, ...). Per round and shader (pen-and-ink, toon, Phong on the teapot) every variant draws one
frame (readback included) in turn, the order reversed every other round, then the same scene without AA and
with MSAA 4. ``pass_cpu_ms``: process CPU time (all llvmpipe threads) of ``EdgeResolve.resolve`` +
``ctx.finish()``, the shading pass finished before it (a second frame); ``frame_ms``: wall time of a frame with
readback, the pass untimed;
``minus_none_ms``: frame_ms minus the frame without AA; ``vs_msaa4``: frame_ms / MSAA 4's. Medians over rounds.

    python bench/bench_aa_pass.py --size 1024x1024 --rounds 15 --variant all:prefilter=0 --variant pre:prefilter=1
"""
from __future__ import annotations

import argparse
import functools
import statistics
import time
from pathlib import Path

COLUMNS = ["shader", "variant", "pass_cpu_ms", "pass_vs_first", "frame_ms", "minus_none_ms", "vs_msaa4"]


def parse_variant(text: str) -> tuple:
    """``"name:key=value,key=value"`` -> ``(name, {key: value})``: ``prefilter`` a bool, ``shaders`` a folder
    holding the edge pass's stage files (``aa_edge.*`` and ``chunks/``, e.g. an older commit's ``shaders/``),
    other values numbers.

    Examples
    --------
    >>> parse_variant("narrow:band=0.5,prefilter=1,shaders=/tmp/old")
    ('narrow', {'band': 0.5, 'prefilter': True, 'shaders': '/tmp/old'})
    """
    name, _, spec = text.partition(":")
    options = {}
    for item in filter(None, spec.split(",")):
        key, _, value = item.partition("=")
        options[key] = bool(int(value)) if key == "prefilter" else value if key == "shaders" else float(value)
    return name, options


def timed_resolve(log: list, shaders=None, **resolve_options):
    """An EdgeResolve class whose resolve, while ``log`` ends with None, replaces it by its process CPU time.

    Timing finishes the GL work before the pass (the shading pass) and after it; otherwise the pass runs as it
    does in a frame, its work queued with the shading pass's. ``shaders``: a folder to compose the pass's stages
    from instead of the package's.
    """
    from renderer.gpu.aa_edge import EdgeResolve
    from renderer.gpu.programs import build_program
    from renderer.gpu.shaderlib import compose

    class Timed(EdgeResolve):
        def _program(self):
            if shaders is None or self._program_object is not None:
                return super()._program()
            stages = [compose(f"aa_edge.{s}", root=Path(shaders)) for s in ("vert", "frag", "geom")]
            self._program_object = build_program(self.ctx, *stages)
            return self._program_object

        def resolve(self, *args, **kw):
            if not log or log[-1] is not None:
                return super().resolve(*args, **{**kw, **resolve_options})
            self.ctx.finish()
            t0 = time.process_time()
            super().resolve(*args, **{**kw, **resolve_options})
            self.ctx.finish()
            log[-1] = (time.process_time() - t0) * 1e3

    return Timed


def make_renderers(variants: list, scene) -> dict:
    """name -> (Renderer, pass-time log) per variant, each with its own edge pass class (made drawing ``scene``)."""
    from renderer.gpu import aa_edge
    from renderer.gpu.pipeline import Renderer

    out, real = {}, aa_edge.EdgeResolve
    for name, options in variants:
        log = []
        init = {k: v for k, v in options.items() if k == "prefilter"}
        cls = timed_resolve(log, **{k: v for k, v in options.items() if k != "prefilter"})
        aa_edge.EdgeResolve = functools.partial(cls, **init)   # the renderer makes its edge pass on first use
        renderer = Renderer()
        try:
            renderer.render(scene)
        finally:
            aa_edge.EdgeResolve = real
        out[name] = (renderer, log)
    return out


def frame_ms(renderer, scene) -> float:
    """Wall time of one frame with readback (ms)."""
    t0 = time.perf_counter()
    renderer.render(scene)
    return (time.perf_counter() - t0) * 1e3


def run(variants: list, *, size: tuple, rounds: int, warmup: int = 2) -> list:
    """Rows per shader x variant (medians over ``rounds``), :data:`COLUMNS`."""
    from renderer.bench.aa import aa_scenes
    by_shader = {}
    for shader, scene in aa_scenes(size=size):
        by_shader.setdefault(shader, {})[scene.output.aa] = scene
    renderers = make_renderers(variants, next(iter(by_shader.values()))["edge"])
    names = [n for n, _ in variants]
    samples = {(s, n): {"pass": [], "frame": []} for s in by_shader for n in names + ["none", "msaa"]}
    first = renderers[names[0]][0]
    for k in range(warmup + rounds):
        for shader, scenes in by_shader.items():
            order = names if k % 2 == 0 else names[::-1]
            for name in order:
                renderer, log = renderers[name]
                renderer.make_current()
                t = frame_ms(renderer, scenes["edge"])
                log.append(None)                       # the next frame times its pass
                renderer.render(scenes["edge"])
                if k >= warmup:
                    samples[(shader, name)]["frame"].append(t)
                    samples[(shader, name)]["pass"].append(log[-1])
            first.make_current()
            for aa in ("none", "msaa"):
                t = frame_ms(first, scenes[aa])
                if k >= warmup:
                    samples[(shader, aa)]["frame"].append(t)
    for renderer, _ in renderers.values():
        renderer.release()
    rows = []
    for shader in by_shader:
        med = {n: {key: statistics.median(v) if v else None for key, v in samples[(shader, n)].items()}
               for n in names + ["none", "msaa"]}
        for name in names:
            m = med[name]
            rows.append({"shader": shader, "variant": name, "pass_cpu_ms": m["pass"],
                         "pass_vs_first": m["pass"] / med[names[0]]["pass"], "frame_ms": m["frame"],
                         "minus_none_ms": m["frame"] - med["none"]["frame"],
                         "vs_msaa4": m["frame"] / med["msaa"]["frame"]})
        for aa in ("none", "msaa"):
            rows.append({"shader": shader, "variant": aa, "pass_cpu_ms": None, "pass_vs_first": None,
                         "frame_ms": med[aa]["frame"], "minus_none_ms": med[aa]["frame"] - med["none"]["frame"],
                         "vs_msaa4": med[aa]["frame"] / med["msaa"]["frame"]})
    return rows


def main(argv=None) -> int:
    from hatchgen.benchkit import machine_header, machine_info, markdown_table, write_text

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", default="1024x1024")
    p.add_argument("--rounds", type=int, default=15)
    p.add_argument("--variant", action="append", default=None, help="name:key=value,... (repeat; the first is the base)")
    p.add_argument("--out", default=None, help="write OUT.md (markdown table with the machine header)")
    a = p.parse_args(argv)
    size = tuple(int(v) for v in a.size.lower().split("x"))
    variants = [parse_variant(v) for v in (a.variant or ["all-edges:prefilter=0", "prefilter:prefilter=1"])]
    rows = run(variants, size=size, rounds=a.rounds)
    fmt = {k: (lambda v: "" if v is None else f"{v:.3f}") for k in COLUMNS[2:]}
    shown = [{k: fmt[k](r[k]) if k in fmt else r[k] for k in COLUMNS} for r in rows]
    table = markdown_table(shown, columns=COLUMNS)
    print(table)
    if a.out:
        from renderer.gpu.context import create_context

        ctx = create_context()
        info = machine_info(gl_renderer=ctx.info["GL_RENDERER"])
        ctx.release()
        notes = [f"teapot {a.size}, {a.rounds} rounds after 2 warm-up rounds; variants: "
                 + "; ".join(f"{n} {o}" for n, o in variants)]
        write_text(Path(a.out).with_suffix(".md"), machine_header(info, title="Edge AA pass A/B", notes=notes)
                   + "\n\n" + table + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
