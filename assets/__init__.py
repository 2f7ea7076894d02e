"""The renderer's shipped data (``meshes/``, ``scenes/``), installed as ``renderer.assets``.

The hand-drawn atlases under ``atlases/handdrawn/`` are hatchgen's and install as ``hatchgen.assets``.
"""
