"""``python -m renderer``: the ``hatchrender`` command line."""
from hatchgen.cli import main_module
from renderer.cli import cli

if __name__ == "__main__":
    main_module(cli, "hatchrender")
