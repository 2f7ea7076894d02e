"""Shared test fixtures: an isolated atlas cache and a GL context that checks glGetError."""
from __future__ import annotations

import os

import pytest
from hypothesis import settings

# CI (CI=true) runs the property tests derandomized: the same examples every run, so a red CI is a real
# regression; local runs keep exploring new examples (failures print the reproducing example).
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    """Every test session gets its own hatchgen cache directory."""
    if "HATCHGEN_CACHE" not in os.environ or os.environ.get("HATCHGEN_TEST_KEEP_CACHE") != "1":
        os.environ["HATCHGEN_CACHE"] = str(tmp_path_factory.mktemp("hatchgen-cache"))
    yield


#: small scenes the GL tests draw: base overrides on top of the default scene
SCENE_BASES = {
    "sphere": {"output.size": [96, 96], "output.samples": 0, "mesh.source": "sphere", "mesh.tessellation": 8,
               "camera.r": 3.0, "camera.theta": 1.3, "style.atlas_size": 64, "light.theta": 0.9, "light.phi": 0.8},
    "basic-sphere": {"output.size": [48, 48], "output.samples": 0, "mesh.source": "sphere", "mesh.tessellation": 8,
                     "camera.r": 3.0, "camera.theta": 1.3, "style.atlas_size": 32, "light.theta": 0.9,
                     "light.phi": 0.8, "style.shader": "basic"},
    "teapot": {"output.size": [128, 128], "output.samples": 0, "mesh.source": "teapot", "mesh.tessellation": 4,
               "camera.r": 3.2, "style.atlas_size": 64},
}


def make_scene(base: str = "sphere", **changes):
    """The one scene factory of the tests: the default scene with ``SCENE_BASES[base]`` and ``changes``
    (``"section.key": value``) applied."""
    from renderer.scene import parse_scene

    return parse_scene({}).replace(**{**SCENE_BASES[base], **changes})


@pytest.fixture(scope="session")
def gl_session():
    from renderer.gpu.context import create_context

    ctx = create_context()
    yield ctx
    ctx.release()


@pytest.fixture
def gl_ctx(gl_session):
    """The session's GL context; fails the test if a GL error is pending before or after it."""
    assert gl_session.error == "GL_NO_ERROR", "GL error pending before the test"
    yield gl_session
    assert gl_session.error == "GL_NO_ERROR", "GL error left by the test"


@pytest.fixture(scope="module")
def renderer(gl_session):
    """A Renderer on the suite's one context, per test module (its caches are released after the module)."""
    from renderer.gpu.pipeline import Renderer

    with Renderer(gl_session) as r:
        yield r
