"""Drive the engines for the export tests: npm packages, a localhost server, headless Chromium, Blender.

Set-up problems fail on CI (``CI`` set) and skip with the reason elsewhere (:func:`require`).
"""
from __future__ import annotations

import contextlib
import functools
import http.server
import json
import os
import shutil
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent / "engines"   # package.json, package-lock.json, the node scripts
NODE_MODULES = HERE / "node_modules"
CHROMIUM = os.environ.get("HATCHGEN_CHROMIUM", "/usr/bin/chromium")


def require(condition: bool, reason: str):
    """Fail on CI (an engine test must never skip silently there), skip with ``reason`` elsewhere."""
    if condition:
        return
    if os.environ.get("CI"):
        pytest.fail(f"engine test set-up missing on CI: {reason} (make test installs it)")
    pytest.skip(reason)


def require_browser():
    require(shutil.which("node") is not None, "node is not installed")
    require((NODE_MODULES / "three" / "package.json").is_file() and (NODE_MODULES / "puppeteer-core").is_dir(),
            f"npm packages missing: run 'npm ci' in {HERE}")
    require(Path(CHROMIUM).is_file(), f"{CHROMIUM} missing: apt-get install chromium")


def require_blender():
    require(shutil.which("blender") is not None, "blender is not installed: apt-get install blender")


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@contextlib.contextmanager
def serve(directory: Path):
    """``python -m http.server`` on 127.0.0.1 (an ephemeral port) in a thread; yields the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(directory))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


def link_node_modules(export_dir: Path):
    """The exported demo imports three from ./node_modules: point it at the tests' npm install."""
    link = Path(export_dir) / "node_modules"
    if not link.exists():
        link.symlink_to(NODE_MODULES, target_is_directory=True)


def capture(base_url: str, pages: list, work: Path, *, frames: int = 0) -> list:
    """Load ``pages`` (query strings of index.html) and return per page its result dict with ``image``.

    ``image`` is (H, W, 3) uint8 (top row first); ``problems`` lists console errors and warnings,
    page errors and failed requests.
    """
    work = Path(work)
    jobs = [{"url": f"{base_url}/index.html?{query}", "pixels": str(work / f"page{i}.rgba"), "frames": frames}
            for i, query in enumerate(pages)]
    (work / "jobs.json").write_text(json.dumps({"jobs": jobs}))
    done = subprocess.run(["node", str(HERE / "three_capture.mjs"), str(work / "jobs.json"), str(work / "result.json")],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, f"three_capture.mjs failed: {done.stderr[-2000:]}"
    data = json.loads((work / "result.json").read_text())
    for job, result in zip(jobs, data["results"]):
        result["browser"] = data["browser"]
        raw = Path(job["pixels"])
        if raw.is_file() and "width" in result:
            result["image"] = np.fromfile(raw, np.uint8).reshape(result["height"], result["width"], 4)[..., :3]
    return data["results"]


def camera_query(scene, *, size: int) -> str:
    """index.html parameters for ``scene``'s camera, light and size (hatchrender's conventions)."""
    cam, light = scene.camera, scene.light
    parts = [f"size={size}", f"theta={cam.theta!r}", f"phi={cam.phi!r}", f"r={cam.r!r}", f"fov={cam.fov!r}"]
    if light.directional is not None:
        parts.append("light=" + ",".join(repr(float(v)) for v in light.directional))
    return "&".join(parts)
