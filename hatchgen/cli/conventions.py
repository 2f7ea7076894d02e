"""The command-line convention both tools follow (``hatchgen`` and ``hatchrender``).

- Every command is a :class:`Command`: ``-h``/``--help``, every option shows its default, and the help
  page ends with an ``Exit codes:`` line (:data:`EXIT_WRITTEN`, :data:`EXIT_MEASURED`, ...).
- Every enumerated option is a :class:`NamedChoice` (a ``click.Choice``, so shell completion lists the
  choices); a bad value is the project's one-line :class:`~hatchgen.errors.InputError` with a suggestion.
- Options that take a folder use :func:`out_dir_callback`, which refuses a name that plainly says "file"
  (``--out r.png``); options that take a file check their suffix where the file is written
  (:func:`hatchgen.io.atomic.check_output_file`).
- stdout carries what a script uses: the path of each result written, one per line, or with ``--json``
  one JSON document; a command that writes no file prints its report there. Everything else
  (summaries, tables for people, notes, progress bars, errors) goes to stderr.

Examples
--------
>>> import click
>>> t = NamedChoice(["box", "none"], what="a mip mode")
>>> t.convert("box", None, None)
'box'
>>> t.convert("boxx", click.Option(["--mips"]), None)
Traceback (most recent call last):
...
hatchgen.errors.InputError: --mips: 'boxx' is not a mip mode (allowed: box, none); did you mean 'box'?
"""
from __future__ import annotations

import difflib
from pathlib import Path

import click

from hatchgen.errors import InputError

__all__ = ["Command", "NamedChoice", "out_dir_callback", "closest", "name_completer", "EXIT_WRITTEN",
           "EXIT_MEASURED", "EXIT_REPORTED", "CONTEXT", "FILE_SUFFIXES"]

#: every command: ``-h`` as well as ``--help``, and ``[default: ...]`` shown for every option that has one
CONTEXT = {"help_option_names": ["-h", "--help"], "show_default": True}

EXIT_WRITTEN = "Exit codes: 0 written, 2 bad input (one line on stderr, nothing written)."
EXIT_MEASURED = ("Exit codes: 0 written and within bounds, 2 bad input (one line on stderr, nothing written), "
                 "3 a measurement outside its bound (the result is still written).")
EXIT_REPORTED = "Exit codes: 0 success, 2 bad input (one line on stderr)."

#: suffixes that make a name plainly a file, refused where a folder is expected
FILE_SUFFIXES = (".png", ".jpg", ".jpeg", ".gif", ".mp4", ".json", ".ktx2", ".csv", ".md", ".txt", ".toml", ".svg",
                 ".pdf", ".webp", ".tif", ".tiff", ".bmp")


def closest(value, allowed) -> str:
    """``"; did you mean 'x'?"`` for the closest allowed name, or an empty string.

    Examples
    --------
    >>> closest("stiple", ["crosshatch", "stipple"])
    "; did you mean 'stipple'?"
    """
    match = difflib.get_close_matches(str(value), list(allowed), n=1, cutoff=0.5)
    return f"; did you mean '{match[0]}'?" if match else ""


def _flag(param) -> str:
    if param is None:
        return "value"
    opts = getattr(param, "opts", None) or [param.name or "value"]
    return max(opts, key=len)


class NamedChoice(click.Choice):
    """A ``click.Choice`` (completion lists the choices) whose bad value is a one-line InputError.

    Parameters
    ----------
    choices : sequence of str
        The allowed values, in the order help and completion show them.
    what : str
        What a value is, for the message: ``"a style"`` gives ``--style: 'x' is not a style (allowed: ...)``.
    """

    def __init__(self, choices, *, what: str):
        super().__init__(list(choices))
        self.what = what

    def convert(self, value, param, ctx):
        if value in self.choices:
            return value
        allowed = ", ".join(self.choices)
        raise InputError(f"{_flag(param)}: {value!r} is not {self.what} (allowed: {allowed}){closest(value, self.choices)}")


def name_completer(names):
    """A ``shell_complete`` callback offering ``names()`` (a callable) and then file paths.

    For options that take a registry name or a path (``--atlas``, ``--mesh``, a scene).
    """
    from click.shell_completion import CompletionItem

    def complete(ctx, param, incomplete):
        items = [CompletionItem(n) for n in names() if n.startswith(incomplete)]
        return items + [CompletionItem(incomplete, type="file")]

    return complete


def out_dir_callback(ctx, param, value):
    """click callback for a folder option: refuse an empty name, or one that plainly names a file.

    An existing folder is always accepted, whatever its name.

    Examples
    --------
    >>> import click
    >>> out_dir_callback(None, click.Option(["--out"]), "out/ramps")
    'out/ramps'
    >>> out_dir_callback(None, click.Option(["--out"]), "r.png")
    Traceback (most recent call last):
    ...
    hatchgen.errors.InputError: --out: 'r.png' is a file name, but --out takes a folder (allowed: a directory path, e.g. out)
    """
    from hatchgen.cli import nonempty_path

    if nonempty_path(ctx, param, value) is None:
        return value
    path = Path(value)
    if path.suffix.lower() in FILE_SUFFIXES and not path.is_dir():
        raise InputError(f"{_flag(param)}: {str(value)!r} is a file name, but {_flag(param)} takes a folder "
                         "(allowed: a directory path, e.g. out)")
    return value


class Command(click.Command):
    """A command of either tool: the shared context settings, and a help page that must end with exit codes."""

    def __init__(self, *args, context_settings=None, **kwargs):
        super().__init__(*args, context_settings={**CONTEXT, **(context_settings or {})}, **kwargs)
        if "Exit codes" not in (self.epilog or "") + (self.help or ""):
            raise TypeError(f"command {self.name!r}: its help has no 'Exit codes' line")
