"""``python -m hatchgen``: the ``hatchgen`` command line."""
from hatchgen.cli import cli, main_module

if __name__ == "__main__":
    main_module(cli, "hatchgen")
