"""Errors a user can act on, and the CLI runner that turns them into exit codes.

Exit codes (documented in the README):
0 success, 2 bad input (one line on stderr, no traceback, no output file),
3 a measurement outside its bound (for example a tone curve that is not monotone).
"""
from __future__ import annotations

import os
import re
import sys

__all__ = ["InputError", "MeasurementError", "run_cli", "EXIT_INPUT", "EXIT_MEASURE"]

EXIT_INPUT = 2
EXIT_MEASURE = 3


class InputError(ValueError):
    """Bad input: the message names the input, the value and what is allowed.

    Library functions name their keyword (``"size: 100 is not a power of two (allowed: 32..4096)"``) and
    pass it as ``key``; another keyword the message refers to is written ``name=value`` (``"supersample: 8
    with size=4096 ..."``). A command line turns both into its flags with :meth:`renamed` (the hatchgen and
    hatchrender commands do it for every error, see :class:`hatchgen.cli.LazyGroup`), so its message reads
    ``"--size: 100 ..."``.

    Parameters
    ----------
    message : str
        One line, starting with the input it is about.
    key : str, optional
        The keyword argument the message is about (its first word).

    Examples
    --------
    >>> exc = InputError("supersample: 8 with size=4096 needs a 32768 px canvas", key="supersample")
    >>> str(exc.renamed({"supersample": "--supersample", "size": "--size"}))
    '--supersample: 8 with --size 4096 needs a 32768 px canvas'
    >>> str(InputError("[style].atlas: 'x' is unknown").renamed({"atlas": "--atlas"}))  # no key: as it is
    "[style].atlas: 'x' is unknown"
    """

    def __init__(self, message: str, *, key: str | None = None):
        super().__init__(" ".join(str(message).split()))
        self.key = key

    def renamed(self, names: dict) -> "InputError":
        """The same error with keyword names replaced by ``names`` (keyword -> CLI flag); itself if it has no key
        or its key is not in ``names``."""
        if self.key not in names:
            return self
        text = str(self)
        if text.startswith(f"{self.key}:"):
            text = names[self.key] + text[len(self.key):]
        for key, flag in names.items():
            text = re.sub(rf"(?<![\w.-]){re.escape(key)}=", f"{flag} ", text)
        out = type(self)(text)
        out.__cause__ = self
        return out


class MeasurementError(RuntimeError):
    """A measurement fell outside its bound (exit code 3)."""


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def run_cli(group, prog: str, argv=None) -> int:
    """Run a click group; map errors to one-line messages and exit codes.

    ``--debug`` anywhere on the command line re-raises with the full traceback.
    """
    import click

    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args or os.environ.get("HATCHGEN_DEBUG") == "1"
    args = [a for a in args if a != "--debug"]
    try:
        rv = group.main(args=args, prog_name=prog, standalone_mode=False)
        return int(rv or 0) if isinstance(rv, int) else 0
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort:
        print(f"{prog}: aborted", file=sys.stderr)
        return 130
    except click.UsageError as exc:
        if debug:
            raise
        where = f" {exc.ctx.command_path}" if exc.ctx is not None else ""
        where = where.replace(f" {prog}", "", 1) if where.startswith(f" {prog}") else where
        print(f"{prog}{where}: error: {_one_line(exc.format_message())}", file=sys.stderr)
        return EXIT_INPUT
    except InputError as exc:
        if debug:
            raise
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except MeasurementError as exc:
        if debug:
            raise
        print(f"{prog}: {_one_line(str(exc))}", file=sys.stderr)
        return EXIT_MEASURE
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
