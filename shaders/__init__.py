"""GLSL stage files and chunks, installed as the data package ``renderer.shaders``.

The repository keeps them at the top level (``shaders/``); ``pyproject.toml`` maps this folder to
``renderer.shaders`` so the wheel carries them and :mod:`renderer.resources` finds them with
:mod:`importlib.resources`, installed or editable.
"""
