"""Errors a user can act on, and the CLI runner that turns them into exit codes.

Exit codes (documented in the README):
0 success, 2 bad input (one line on stderr, no traceback, no output file),
3 a measurement outside its bound (for example a tone curve that is not monotone).
"""
from __future__ import annotations

import os
import sys

__all__ = ["InputError", "MeasurementError", "run_cli", "EXIT_INPUT", "EXIT_MEASURE"]

EXIT_INPUT = 2
EXIT_MEASURE = 3

#: keyword arguments whose command-line flag is not ``--`` + the keyword with dashes
FLAGS = {"out_dir": "--out", "nested": "--nest", "crops": "--crop"}


class InputError(ValueError):
    """Bad input: the message names the input, the value and what is allowed.

    Library functions name the keyword argument (``InputError("100 is not a power of two ...",
    keyword="size")`` reads ``"size: 100 is not ..."``); the command line names its flag instead
    (:meth:`for_flag`, applied by :func:`run_cli`), so a Python caller never reads about a flag.

    Parameters
    ----------
    message : str
        One line, for example ``"100 is not a power of two (allowed: 32..4096)"``.
    keyword : str, optional
        The keyword argument the message is about; it prefixes the message.

    Examples
    --------
    >>> e = InputError("100 is not a power of two", keyword="size")
    >>> str(e), str(e.for_flag("--size"))
    ('size: 100 is not a power of two', '--size: 100 is not a power of two')
    """

    def __init__(self, message: str, *, keyword: str | None = None):
        self.keyword = keyword
        self.detail = " ".join(str(message).split())
        super().__init__(f"{keyword}: {self.detail}" if keyword else self.detail)

    def for_flag(self, flag: str | None = None) -> "InputError":
        """The same error naming a command-line flag (default ``--`` + the keyword with dashes)."""
        if not self.keyword:
            return self
        flag = flag or "--" + self.keyword.replace("_", "-")
        return InputError(f"{flag}: {self.detail}")


class MeasurementError(RuntimeError):
    """A measurement fell outside its bound (exit code 3)."""


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def run_cli(group, prog: str, argv=None) -> int:
    """Run a click group; map errors to one-line messages and exit codes.

    ``--debug`` anywhere on the command line re-raises with the full traceback. A bare ``prog`` (no
    command) prints the help page on stdout and returns 0, like ``prog --help``.
    """
    import click

    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args or os.environ.get("HATCHGEN_DEBUG") == "1"
    args = [a for a in args if a != "--debug"]
    no_args = getattr(click.exceptions, "NoArgsIsHelpError", ())
    try:
        rv = group.main(args=args, prog_name=prog, standalone_mode=False)
        return int(rv or 0) if isinstance(rv, int) else 0
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except no_args as exc:  # a bare `hatchgen`: the normal help page, as with --help
        click.echo(exc.ctx.get_help())
        return 0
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
        print(f"{prog}: error: {exc.for_flag(FLAGS.get(exc.keyword))}", file=sys.stderr)
        return EXIT_INPUT
    except MeasurementError as exc:
        if debug:
            raise
        print(f"{prog}: {_one_line(str(exc))}", file=sys.stderr)
        return EXIT_MEASURE
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
