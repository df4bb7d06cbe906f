"""The ``airlint`` command line: a thin dispatcher over the modules of ``airlint.commands``.

Each command module exposes ``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed namespace and returning the exit status.
Only the module of the command being run is imported (every one for the top-level help), so
that ``airlint check`` does not pay for what ``show`` draws with.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Iterable
from contextlib import suppress
from typing import Any, NoReturn

from airlint import __version__
from airlint.errors import UsageError

COMMANDS = ("check", "fix", "mix", "rule", "show")
"""The modules of ``airlint.commands``, one per command."""


class ArgumentError(UsageError):
    """A command line argparse rejects: reported with the usage and a ``--help`` hint."""

    def __init__(self, message: str, usage: str, prog: str) -> None:
        super().__init__(message)
        self.usage = usage
        self.prog = prog


def terminal_columns() -> int:
    """The terminal's width as :func:`shutil.get_terminal_size` tells it (``COLUMNS``, then
    the terminal of standard output, then 80), without importing :mod:`shutil`."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns if columns > 0 else 80


class _Formatter(argparse.HelpFormatter):
    """argparse's help formatter, given the width: asked for none, it imports :mod:`shutil`
    (with its compression modules, about 2 ms) for every parser, in every run."""

    def __init__(self, prog: str) -> None:
        super().__init__(prog, width=terminal_columns() - 2)  # argparse keeps 2 columns free


class _Parser(argparse.ArgumentParser):
    """argparse's parser that never guesses: an abbreviated option (``--add`` for
    ``--add-suppressions``) is refused, not expanded; an error shows the usage and a hint."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        kwargs["allow_abbrev"] = False
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        raise ArgumentError(message, self.format_usage(), self.prog)


TOP_LEVEL_OPTIONS = ("-h", "--help", "-V", "--version")


def build_parser(commands: tuple[str, ...] = COMMANDS) -> argparse.ArgumentParser:
    """The parser, with the subparsers of ``commands``."""
    parser = _Parser(
        prog="airlint",
        description="Lint and fix Paparazzi airframe mixing tables.",
        epilog="Run 'airlint COMMAND --help' for a command's options.",
    )
    parser.add_argument("-V", "--version", action="version", version=f"airlint {__version__}")
    subparsers = parser.add_subparsers(
        dest="command", metavar="COMMAND", parser_class=_Parser, title="commands"
    )
    subparsers.required = True
    for name in commands:
        importlib.import_module(f"airlint.commands.{name}").register(subparsers)
    return parser


def commands_of(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


SIMILARITY = 0.75
"""How alike (:class:`difflib.SequenceMatcher` ratio) a known word must be to a mistyped one
to be suggested: ``--strcit`` gives ``--strict`` (0.86), ``--bogus`` gives no ``--jobs`` (0.62)."""


def _close_matches(word: str, candidates: Iterable[str]) -> list[str]:
    """The one candidate a mistyped ``word`` plausibly meant: the only one it begins (``--add``
    for ``--add-suppressions``), else the most alike at :data:`SIMILARITY` or more."""
    import difflib  # noqa: PLC0415 (only for a mistyped word)

    candidates = list(candidates)
    started = [c for c in candidates if c.startswith(word) and len(word.lstrip("-")) >= 2]
    if len(started) == 1:
        return started
    return difflib.get_close_matches(word, candidates, n=1, cutoff=SIMILARITY)


def _unrecognized(command: argparse.ArgumentParser, extra: list[str]) -> NoReturn:
    options = [option for action in command._actions for option in action.option_strings]
    word = extra[0].partition("=")[0]
    close = _close_matches(word, options) if word.startswith("-") else []
    hint = f" (did you mean {close[0]}?)" if close else ""
    raise ArgumentError(
        f"unrecognized arguments: {' '.join(extra)}{hint}", command.format_usage(), command.prog
    )


def _usage() -> str:
    return build_parser(()).format_usage()


def _precheck(argv: list[str]) -> str | None:
    """What argparse words badly: no command at all, an unknown option before the command
    (``--verison``), an unknown command (``chek``); each with a suggestion when one is close.
    Returns the command, or None when argparse is to print the help or the version."""
    if not argv:
        raise ArgumentError("no command given", _usage(), "airlint")
    commands = COMMANDS
    for word in argv:
        if word in TOP_LEVEL_OPTIONS:
            return None  # argparse prints the help or the version
        if word.startswith("-"):
            close = _close_matches(word, TOP_LEVEL_OPTIONS)
            hint = f" (did you mean {close[0]}?)" if close else ""
            raise ArgumentError(f"unknown option {word}{hint}", _usage(), "airlint")
        if word not in commands:
            close = _close_matches(word, commands)
            hint = f" (did you mean {close[0]}?)" if close else ""
            known = ", ".join(commands)
            raise ArgumentError(
                f"unknown command {word!r}{hint}; commands: {known}", _usage(), "airlint"
            )
        return word
    return None


def main(argv: list[str] | None = None) -> int:
    """Run airlint; returns (and, as a console script, exits with) the exit status."""
    arguments = sys.argv[1:] if argv is None else list(argv)
    try:
        command = _precheck(arguments)
        if command is not None:
            parser = build_parser((command,))
        else:  # the help lists every command; the version needs none of them
            parser = build_parser(() if arguments[0] in ("-V", "--version") else COMMANDS)
        args, extra = parser.parse_known_args(arguments)
        if extra:
            _unrecognized(commands_of(parser)[args.command], extra)
        status: int = args.func(args)
    except ArgumentError as error:
        sys.stderr.write(error.usage)
        print(f"{error.prog}: error: {error}", file=sys.stderr)
        print(f"Run '{error.prog} --help' for more information.", file=sys.stderr)
        return 2
    except UsageError as error:
        print(f"airlint: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # the reader went away (`| head`): stop quietly, as other tools do
        _quiet_stdout()
        return 1
    except OSError as error:  # the output cannot be written (a full disk, /dev/full)
        if error.filename is not None:
            raise  # not the output's: a defect, as any other
        _quiet_stdout()
        _say(f"airlint: error: cannot write the output: {error.strerror or error}")
        return 2
    return status


def _say(line: str) -> None:
    """``line`` on standard error, when that can be written at all."""
    with suppress(OSError, ValueError, AttributeError):
        print(line, file=sys.stderr, flush=True)


def run() -> NoReturn:
    """The ``airlint`` command (console script and ``python -m airlint``): :func:`main`, then
    exit with its status.

    OpenBLAS runs one thread unless ``OPENBLAS_NUM_THREADS`` says otherwise. The standard
    streams are flushed first, so that an output that cannot be written (a full
    disk, ``/dev/full``) is one line and exit 2 rather than a traceback at shutdown; a reader
    of a pipe that went away is reported as Python does.
    """
    # The mixing math multiplies matrices of at most a few dozen rows, which one thread does
    # in microseconds; numpy's OpenBLAS would start a thread per core on import (some 0.1 s of
    # CPU in every process, workers included). A value the user set is kept.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    if sys.stdout is None:  # started with standard output closed (`>&-`)
        _say("airlint: error: standard output is closed; nothing can be reported")
        sys.exit(2)
    for stream in (sys.stdout, sys.stderr):  # PYTHONIOENCODING=ascii: escape, never crash
        if getattr(stream, "errors", None) == "strict" and hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace")
    status = main()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BrokenPipeError:
        sys.exit(status)
    except (OSError, ValueError) as error:
        _quiet_stdout()
        _say(f"airlint: error: cannot write the output: {getattr(error, 'strerror', error)}")
        os._exit(2)  # the streams still hold what cannot be written: no second attempt
    sys.exit(status)


def _quiet_stdout() -> None:
    """Point standard output at the null device, so that the interpreter's last flush to the
    closed pipe prints no traceback."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # no real file descriptor (a test's captured stdout)
        pass


if __name__ == "__main__":
    run()
