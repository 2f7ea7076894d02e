"""Where hatchgen's shipped data lives: read with :mod:`importlib.resources`, never via the repository.

``pyproject.toml`` maps ``assets/atlases/handdrawn/`` to the data package ``hatchgen.assets``; the same
code finds it in a wheel install and in an editable checkout.

Examples
--------
>>> (handdrawn_dir() / "pencil.json").is_file()
True
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

__all__ = ["package_dir", "handdrawn_dir"]


def package_dir(package: str) -> Path:
    """The folder of the installed data package ``package`` as a real path.

    Raises ``RuntimeError`` when the package is not on the file system (a zip import), which hatchgen
    does not support: its readers open files by path.
    """
    root = resources.files(package)
    if not isinstance(root, Path):
        try:
            root = Path(str(root))
        except TypeError:  # pragma: no cover - a zipped install
            raise RuntimeError(f"{package}: data must be installed on the file system, not in a zip") from None
    return root


def handdrawn_dir() -> Path:
    """The shipped hand-drawn sets (``pencil.json``, ``comic.json`` and their images)."""
    return package_dir("hatchgen.assets")
