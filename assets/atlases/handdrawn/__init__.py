"""The shipped hand-drawn tone sets (MIT, see LICENSE here), installed as ``hatchgen.assets``."""
