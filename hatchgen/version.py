"""The one version of the distribution (``pyproject.toml`` reads it; ``hatchgen.__version__`` re-exports it)."""
__version__ = "0.1.0"
