"""The viewer in a real window under Xvfb, driven by xdotool like a person.

Each style key must turn the window's picture into the offscreen ``Renderer.render``
of the same state (SSIM >= 0.95, and closer to it, in mean absolute difference, than to
any other step's render);
drags and the wheel must change the camera / light that the viewer reports, and the
picture into the render at the reported state; a resize must give a framebuffer of
the new size. Skipped, with the reason, only where no X server can start.
"""
from __future__ import annotations

import os
import queue
import re
import select
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.window

SIZE = 256
SSIM_MIN = 0.95
SCENE_TOML = """
[camera]
r = 3.5
[style]
atlas_size = 128
[output]
size = [512, 512]
samples = 4
"""
# key -> scene overrides that the picture must then match (written out here, not taken from viewer_state)
KEY_STEPS = [
    ("b", {"style.shader": "basic"}),
    ("t", {"style.shader": "toon"}),
    ("p", {"style.shader": "penink", "style.atlas": "pencil"}),
    ("o", {"style.shader": "penink", "style.atlas": "crosshatch"}),
    ("i", {"style.shader": "penink", "style.atlas": "comic"}),
    ("u", {"style.shader": "penink", "style.atlas": "bricks"}),
    ("w", {"style.shader": "wireframe"}),
    ("f", {"style.shader": "textured"}),                          # the bricks strip, uv-mapped
    ("o m", {"style.shader": "penink", "style.atlas": "crosshatch", "style.mode": "seed"}),
    ("l", {"style.lighting": "vertex"}),
]
STATE_RE = re.compile(r"camera theta=(?P<theta>[-\d.]+) phi=(?P<phi>[-\d.]+) r=(?P<r>[-\d.]+) \| "
                      r"light theta=(?P<ltheta>[-\d.]+) phi=(?P<lphi>[-\d.]+) r=(?P<lr>[-\d.]+) \| (?P<w>\d+)x(?P<h>\d+)")


@pytest.fixture(scope="module")
def display():
    """An Xvfb display (``:N``, chosen free by Xvfb itself through -displayfd), or a skip saying why not."""
    xvfb, xdotool = shutil.which("Xvfb"), shutil.which("xdotool")
    if xvfb is None:
        pytest.skip("no X server can start: Xvfb is not installed (apt-get install xvfb; `make test` does it)")
    if xdotool is None:
        pytest.skip("xdotool is not installed (apt-get install xdotool; `make test` does it)")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen([xvfb, "-displayfd", str(write_fd), "-screen", "0", "640x480x24", "+extension", "GLX",
                             "-nolisten", "tcp", "-noreset"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_fd)
    number = b""
    deadline = time.monotonic() + 15
    while not number.endswith(b"\n") and time.monotonic() < deadline and proc.poll() is None:
        ready, _, _ = select.select([read_fd], [], [], 0.2)
        if ready:
            chunk = os.read(read_fd, 16)
            if not chunk:
                break
            number += chunk
    os.close(read_fd)
    if not number.strip().isdigit():
        proc.kill()
        err = proc.communicate(timeout=5)[1].decode(errors="replace").strip().splitlines()[-3:]
        pytest.skip(f"no X server can start: Xvfb failed ({' / '.join(err) or 'no display number'})")
    yield f":{number.decode().strip()}"
    proc.terminate()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


class ViewerProcess:
    """``hatchrender view`` in a subprocess; stdout (screenshot paths) and stderr lines are collected by threads."""

    def __init__(self, args, *, env, cwd):
        self.proc = subprocess.Popen([sys.executable, "-c", "from renderer.cli import main; raise SystemExit(main())",
                                      "view", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     env=env, cwd=cwd)
        self.stdout, self.stderr_lines = queue.Queue(), []
        threading.Thread(target=self._pump, args=(self.proc.stdout, self.stdout.put), daemon=True).start()
        threading.Thread(target=self._pump, args=(self.proc.stderr, self.stderr_lines.append), daemon=True).start()

    @staticmethod
    def _pump(stream, sink):
        for line in stream:
            sink(line.rstrip("\n"))

    def stderr(self) -> str:
        return "\n".join(self.stderr_lines[-30:])

    def next_path(self, timeout=30.0) -> Path:
        try:
            return Path(self.stdout.get(timeout=timeout))
        except queue.Empty:
            raise AssertionError(f"no screenshot path on stdout within {timeout} s; stderr:\n{self.stderr()}") from None


def _xdotool(display, *args, timeout=20.0) -> str:
    done = subprocess.run(["xdotool", *args], env=dict(os.environ, DISPLAY=display), capture_output=True, text=True,
                          timeout=timeout)
    assert done.returncode == 0, f"xdotool {' '.join(args)}: {done.stderr.strip()}"
    return done.stdout.strip()


def _ssim(a, b) -> float:
    from skimage.metrics import structural_similarity

    return float(structural_similarity(a, b, channel_axis=2, data_range=255))


def _load(path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"))


@pytest.fixture(scope="module")
def offscreen(gl_session):
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_session) as renderer:  # the suite's one context: a second one would steal "current"
        yield renderer


@pytest.mark.slow
def test_viewer_window_keys_drags_resize(display, tmp_path, offscreen):
    from renderer.scene import load_scene

    scene_path = tmp_path / "scene.toml"
    scene_path.write_text(SCENE_TOML)
    base = load_scene(scene_path).replace(**{"output.size": [SIZE, SIZE]})
    shots = tmp_path / "shots"
    shots.mkdir()
    # the expected frames first: this also fills the atlas cache the viewer then reads
    overrides, expected = {}, []
    for keys, change in KEY_STEPS:
        overrides.update(change)
        expected.append(offscreen.render(base.replace(**overrides)))

    viewer = ViewerProcess([str(scene_path), "--size", f"{SIZE}x{SIZE}", "--screenshot-dir", str(shots)],
                           env=dict(os.environ, DISPLAY=display), cwd=tmp_path)
    try:
        wid, deadline = "", time.monotonic() + 30
        while not wid and viewer.proc.poll() is None and time.monotonic() < deadline:
            found = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", "^hatchrender view"],
                                   env=dict(os.environ, DISPLAY=display), capture_output=True, text=True)
            wid = found.stdout.split()[0] if found.returncode == 0 and found.stdout.split() else ""
            time.sleep(0.1)
        assert wid, f"no viewer window within 30 s; rc={viewer.proc.poll()} stderr:\n{viewer.stderr()}"
        _xdotool(display, "windowfocus", "--sync", wid)

        def shot(*keys):
            """Press keys then s; return the screenshot and the state the viewer reported for it."""
            _xdotool(display, "key", "--delay", "30", *keys, "s")
            path = viewer.next_path()
            assert path.parent == shots and path.name.startswith("hatchrender_") and path.suffix == ".png"
            deadline = time.monotonic() + 5
            while not any(str(path) in line for line in viewer.stderr_lines) and time.monotonic() < deadline:
                time.sleep(0.02)
            line = next(line for line in viewer.stderr_lines if f"saved {path}" in line)
            found = STATE_RE.search(line)
            assert found, line
            return _load(path), {k: float(v) for k, v in found.groupdict().items()}

        first, state0 = shot()
        assert first.shape == (SIZE, SIZE, 3)
        assert _ssim(first, offscreen.render(base)) >= SSIM_MIN
        assert (state0["theta"], state0["phi"], state0["r"]) == pytest.approx((1.2, 0.0, 3.5))

        previous, scores = first, []
        for index, (keys, _change) in enumerate(KEY_STEPS):
            image, _ = shot(*keys.split())
            similarity = _ssim(image, expected[index])
            scores.append(round(similarity, 4))
            assert similarity >= SSIM_MIN, f"key {keys!r}: SSIM {similarity:.3f} < {SSIM_MIN}"
            distance = [np.abs(image.astype(int) - e).mean() for e in expected]  # closest to its own state's render
            distinct = [j for j, e in enumerate(expected) if not np.array_equal(e, expected[index])]
            assert all(distance[index] < distance[j] for j in distinct), f"key {keys!r}: {distance}"
            assert np.abs(image.astype(int) - previous).mean() > 0.05, f"key {keys!r} did not change the picture"
            previous = image
        print("SSIM per key:", dict(zip([k for k, _ in KEY_STEPS], scores)))

        scene = base.replace(**overrides)

        def drag(button, dx, dy):
            _xdotool(display, "mousemove", "--window", wid, str(SIZE // 2), str(SIZE // 2), "mousedown", button,
                     *sum((["mousemove_relative", "--", str(dx // 4), str(dy // 4)] for _ in range(4)), []),
                     "mouseup", button)

        def check_render(image, state):
            changed = scene.replace(**{"camera.theta": state["theta"], "camera.phi": state["phi"],
                                       "camera.r": state["r"], "light.theta": state["ltheta"],
                                       "light.phi": state["lphi"], "light.r": state["lr"]})
            assert _ssim(image, offscreen.render(changed)) >= SSIM_MIN

        _, before = shot()
        drag("1", 60, 0)                                              # left drag: camera φ
        image, after = shot()
        assert after["phi"] == pytest.approx(before["phi"] + 0.6, abs=0.05)
        assert after["theta"] == pytest.approx(before["theta"], abs=1e-6) and after["ltheta"] == before["ltheta"]
        assert np.abs(image.astype(int) - previous).mean() > 0.5
        check_render(image, after)

        drag("1", 0, 40)                                              # drag down: θ grows (camera lower)
        image, state = shot()
        assert state["theta"] == pytest.approx(after["theta"] + 0.4, abs=0.05)
        check_render(image, state)

        drag("3", 0, 40)                                              # right drag down: r grows
        image, state2 = shot()
        assert state2["r"] > state["r"] + 0.5 and state2["phi"] == state["phi"]
        check_render(image, state2)

        drag("2", 40, 0)                                              # middle drag: the light, not the camera
        image, state3 = shot()
        assert state3["lphi"] == pytest.approx(state2["lphi"] + 0.4, abs=0.05)
        assert (state3["theta"], state3["phi"], state3["r"]) == (state2["theta"], state2["phi"], state2["r"])
        check_render(image, state3)

        _xdotool(display, "click", "4")                               # wheel up: zoom in
        image, state4 = shot()
        assert state4["r"] == pytest.approx(state3["r"] * 0.9, abs=1e-4)
        check_render(image, state4)

        _xdotool(display, "windowsize", wid, "200", "150")            # resize: new framebuffers
        for _ in range(20):
            image, state5 = shot()
            if image.shape[:2] == (150, 200):
                break
            time.sleep(0.1)
        assert image.shape == (150, 200, 3) and (state5["w"], state5["h"]) == (200, 150)
        scene = scene.replace(**{"output.size": [200, 150]})
        check_render(image, state5)

        deadline = time.monotonic() + 5                                  # the caption's status: mode, camera, fps
        while "200x150" not in (caption := _xdotool(display, "getwindowname", wid)) and time.monotonic() < deadline:
            time.sleep(0.1)                                              # (status updates at most every 0.5 s)
        assert caption.startswith("hatchrender view: penink crosshatch seed vertex | camera theta=") and \
            "200x150" in caption and "ms/frame" in caption, caption
        _xdotool(display, "key", "h")
        _xdotool(display, "key", "Escape")
        assert viewer.proc.wait(timeout=15) == 0, viewer.stderr()
        assert any("hatchrender view controls:" in line for line in viewer.stderr_lines), viewer.stderr()
        assert any(re.search(r"\| \d+x\d+ \| [\d.]+ ms/frame \(\d+ fps\)$", line) for line in viewer.stderr_lines)
        assert "Traceback" not in viewer.stderr()
    finally:
        if viewer.proc.poll() is None:
            viewer.proc.kill()
            viewer.proc.wait()


def test_view_without_display_is_a_one_line_input_error(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    done = subprocess.run([sys.executable, "-c", "from renderer.cli import main; raise SystemExit(main())", "view"],
                          env=env, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().count("\n") == 0 and "DISPLAY" in done.stderr


def test_view_bad_size_is_an_input_error(tmp_path):
    done = subprocess.run([sys.executable, "-c", "from renderer.cli import main; raise SystemExit(main())", "view",
                           "--size", "0x10"], env=dict(os.environ, DISPLAY=":12345"), cwd=tmp_path,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "--size" in done.stderr, done.stderr


def test_a_state_that_cannot_draw_goes_back_to_the_last_good_one():
    """The viewer's frame logic (no window): bad input from the pipeline is a message, not a crash."""
    import io

    from hatchgen.errors import InputError
    from renderer.scene import parse_scene
    from renderer.viewer.window import Viewer
    from renderer.viewer.state import ViewerState

    class FakeRenderer:
        def __init__(self):
            self.drawn = []

        def mesh(self, scene):
            return None

        def framed(self, scene, mesh):
            return scene, []

        def draw(self, scene):
            if scene.style.mode == "seed":
                raise InputError("[style].mode: 'seed' needs a 5-tone atlas")
            self.drawn.append(scene.style.mode)
            return "fbo"

    class FakeContext:
        screen = "screen"

        def __init__(self):
            self.copies = []

        def copy_framebuffer(self, dst, src):
            self.copies.append((dst, src))

        def finish(self):
            pass

    class FakeWindow:
        def get_framebuffer_size(self):
            return 64, 48

        def push_handlers(self, handler):
            pass

    viewer = Viewer(parse_scene({}), window=FakeWindow(), ctx=FakeContext(), renderer=FakeRenderer(), err=io.StringIO())
    viewer.draw_frame()
    good = viewer.state
    viewer.state = viewer.state.on_key("m")[0]
    viewer.draw_frame()
    assert viewer.state is good and viewer.renderer.drawn == ["array", "array"]
    assert viewer.ctx.copies == [("screen", "fbo")] * 2
    assert "needs a 5-tone atlas (back to the last state that drew)" in viewer.err.getvalue()
    viewer.last_good = None
    viewer.state = viewer.state.on_key("m")[0]
    with pytest.raises(InputError):                                  # nothing drew yet: the CLI reports it
        viewer.draw_frame()
