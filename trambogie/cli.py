"""The ``trambogie`` command line.  Thin: each command group lives in
``trambogie/commands/<group>.py`` with a ``register(subparsers)`` function that adds its
parser and sets ``func`` to a handler ``func(args) -> int``.

Errors that are the user's (bad parameter, bad file) are printed as one line and exit 2;
they never show a traceback.  Anything else is a bug of ours: it is reported as one
"internal error" line (exit 3) naming the exception, with the traceback when the
environment variable ``TRAMBOGIE_DEBUG`` is set.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from trambogie import __version__
from trambogie.errors import UserError
from trambogie.params import ParameterError

# Command groups in the order they appear in --help.  A group is a module in
# trambogie/commands exposing register(subparsers).
GROUPS = ("minimal", "contact", "run", "modes", "reduce", "calibrate", "compare", "sweep",
          "polygon", "figures", "log", "listing")
DEBUG_ENV = "TRAMBOGIE_DEBUG"  # set (to anything) to see the traceback of an internal error


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="trambogie",
        description="Self-excited lateral vibrations of tram wheelsets in tight curves.",
    )
    parser.add_argument("--version", action="version", version=f"trambogie {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for group in GROUPS:
        try:
            module = importlib.import_module(f"trambogie.commands.{group}")
        except ModuleNotFoundError as exc:
            if exc.name == f"trambogie.commands.{group}":
                continue  # group not built yet
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return int(args.func(args) or 0)
    except (ParameterError, UserError, FileNotFoundError) as exc:
        print(f"trambogie: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("trambogie: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # output piped into a command that stopped reading (e.g. `| head`): not an error
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except Exception as exc:  # a bug of ours, not the user's: one line, traceback on demand
        if os.environ.get(DEBUG_ENV):
            raise
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        print(f"trambogie: internal error: {type(exc).__name__}: {first[:300]} (set "
              f"{DEBUG_ENV}=1 for the traceback; please report it)", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
