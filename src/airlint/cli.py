"""The ``airlint`` command line: a thin dispatcher over the modules of ``airlint.commands``.

Each command module exposes ``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed namespace and returning the exit status.
Command modules import their heavy dependencies inside ``func`` so that start-up stays cheap.
"""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn

from airlint import __version__
from airlint.commands import check, fix, mix, rule, show
from airlint.errors import UsageError

COMMAND_MODULES = (check, fix, mix, rule, show)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="airlint", description="Lint and fix Paparazzi airframe mixing tables.")
    parser.add_argument("--version", action="version", version=f"airlint {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    for module in COMMAND_MODULES:
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run airlint; returns (and, as a console script, exits with) the exit status."""
    try:
        args = build_parser().parse_args(argv)
        status: int = args.func(args)
    except UsageError as error:
        print(f"airlint: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 1
    return status


if __name__ == "__main__":
    sys.exit(main())
