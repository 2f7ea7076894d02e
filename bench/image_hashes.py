"""Hash every image the refactors must keep byte-identical (issue 13, "The house").

``python bench/image_hashes.py --write bench/results/image_hashes.json`` renders and hashes

- every scene in ``assets/scenes/`` (as the file says: its own size, samples, atlas);
- every shader x mode x atlas preset of the scene schema at 96 x 72 px (MSAA 4);
- the ``hatchrender bench`` quick sweep: each scene of the sweep and its ground truth (256 px, 4x truth);
- ``make demo`` (``--size 256``): every file it writes (PNGs, atlas JSON/PNG/KTX2, ramps);

and ``--check FILE`` renders them again and exits 1 naming every hash that changed (0 when all match).
Each hash is the SHA-256 of the (H, W, 3) uint8 frame's bytes and shape (scenes, combinations, sweep) or of
the file's bytes (demo). The script reaches the renderer only through names that exist before and after
the restructuring (it looks the moved modules up under both paths).
"""
from __future__ import annotations

import argparse
import hashlib
import importlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _module(*names):
    """The first importable module of ``names`` (old and new locations of a moved module)."""
    for name in names:
        try:
            return importlib.import_module(name)
        except ModuleNotFoundError:
            continue
    raise ModuleNotFoundError(" / ".join(names))


def _digest(image: np.ndarray) -> str:
    a = np.ascontiguousarray(image)
    return hashlib.sha256(repr((a.shape, a.dtype.str)).encode() + a.tobytes()).hexdigest()


def _renderer():
    from renderer import Renderer

    return Renderer()


def scene_hashes(renderer) -> dict:
    from renderer import load_scene

    out = {}
    for path in sorted((ROOT / "assets" / "scenes").glob("*.toml")):
        out[f"scene/{path.stem}"] = _digest(renderer.render(load_scene(path)))
    return out


def combination_hashes(renderer) -> dict:
    scene_mod = _module("renderer.scene")
    from renderer import load_scene

    base = load_scene("teapot_penink", overrides={"output.size": [96, 72]})
    out = {}
    for shader in scene_mod.SHADERS:
        for mode in scene_mod.MODES:
            for atlas in scene_mod.ATLAS_PRESETS:
                scene = base.replace(**{"style.shader": shader, "style.mode": mode, "style.atlas": atlas})
                out[f"combo/{shader}/{mode}/{atlas}"] = _digest(renderer.render(scene))
    return out


def sweep_hashes(renderer) -> dict:
    rb = _module("renderer.bench.sweep", "renderer.bench")
    out = {}
    for scene in rb.sweep_scenes(quick=True):
        name = rb.config_name(scene)
        out[f"sweep/{name}"] = _digest(renderer.render(scene))
        out[f"sweep-truth/{name}"] = _digest(renderer.render(rb.truth_scene(scene)))
    return out


def demo_hashes() -> dict:
    demo = _module("renderer.cli.demo", "renderer.demo")
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        stdout = sys.stdout
        sys.stdout = open("/dev/null", "w")  # the demo prints each file it writes
        try:
            code = demo.main(["--out", tmp, "--size", "256"])
        finally:
            sys.stdout.close()
            sys.stdout = stdout
        if code != 0:
            raise SystemExit(f"demo exited {code}")
        for path in sorted(Path(tmp).rglob("*")):
            if path.is_file():
                out[f"demo/{path.relative_to(tmp)}"] = hashlib.sha256(path.read_bytes()).hexdigest()
    return out


def all_hashes() -> dict:
    with _renderer() as renderer:
        hashes = {**scene_hashes(renderer), **combination_hashes(renderer), **sweep_hashes(renderer)}
    hashes.update(demo_hashes())
    return hashes


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = ap.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=Path, help="write the hashes to this JSON file")
    group.add_argument("--check", type=Path, help="compare with the hashes in this JSON file")
    args = ap.parse_args(argv)
    hashes = all_hashes()
    if args.write:
        args.write.write_text(json.dumps(hashes, indent=1, sort_keys=True) + "\n")
        print(f"{len(hashes)} hashes written to {args.write}")
        return 0
    before = json.loads(args.check.read_text())
    changed = sorted(k for k in before.keys() | hashes.keys() if before.get(k) != hashes.get(k))
    for key in changed:
        print(f"changed: {key}", file=sys.stderr)
    print(f"{len(hashes)} hashes, {len(before)} before, {len(changed)} differ")
    return 1 if changed else 0


if __name__ == "__main__":
    raise SystemExit(main())
