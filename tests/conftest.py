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

    r = Renderer(gl_session)
    yield r
    r.release()
