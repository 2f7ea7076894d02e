"""Shared test fixtures: an isolated atlas cache and a GL context that checks glGetError."""
from __future__ import annotations

import os

import pytest


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    """Every test session gets its own hatchgen cache directory."""
    if "HATCHGEN_CACHE" not in os.environ or os.environ.get("HATCHGEN_TEST_KEEP_CACHE") != "1":
        os.environ["HATCHGEN_CACHE"] = str(tmp_path_factory.mktemp("hatchgen-cache"))
    yield


@pytest.fixture(scope="session")
def gl_session():
    from renderer.context import create_context

    ctx = create_context()
    yield ctx
    ctx.release()


@pytest.fixture
def gl_ctx(gl_session):
    """The session's GL context; fails the test if a GL error is pending before or after it."""
    assert gl_session.error == "GL_NO_ERROR", "GL error pending before the test"
    yield gl_session
    assert gl_session.error == "GL_NO_ERROR", "GL error left by the test"
