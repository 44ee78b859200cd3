"""The ``pinarm`` command line.

Every subcommand turns a :class:`~pinarm.errors.PinarmError` (and any other failure) into one line
on stderr and a non-zero exit status: no traceback reaches the user. An unknown option is reported
by the subcommand that got it, and the library's messages name flags (``--package-dir DIR``), not
Python arguments (``package_dirs=[...]``).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from pinarm.cli._shared import CommandParser, speak_cli
from pinarm.cli.animate import add as _add_animate
from pinarm.cli.compare import add_compare
from pinarm.cli.info import add as _add_info
from pinarm.cli.simulate import add as _add_simulate
from pinarm.cli.sweep import add as _add_sweep
from pinarm.errors import PinarmError

EXIT_ERROR = 2
EXIT_INTERNAL = 3


COMMANDS: list[Callable[[Any], None]] = [
    _add_info,
    add_compare,
    _add_simulate,
    _add_animate,
    _add_sweep,
]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="pinarm",
        description="Load, check, control, measure and watch a robot arm's rigid-body dynamics.",
    )
    from pinarm._version import __version__

    parser.add_argument("--version", action="version", version=f"pinarm {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=CommandParser)
    for add in COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return EXIT_ERROR
    saved_format = warnings.formatwarning
    with warnings.catch_warnings(), np.printoptions(precision=6, suppress=True, linewidth=100):
        warnings.simplefilter("default")
        warnings.formatwarning = _format_warning
        try:
            return int(args.run(args))
        except PinarmError as err:
            print(f"pinarm {args.command}: error: {speak_cli(str(err))}", file=sys.stderr)
            return EXIT_ERROR
        except OSError as err:  # a file the user named cannot be written or read
            where = f" {err.filename}" if err.filename else ""
            print(
                f"pinarm {args.command}: error: cannot write{where}: {err.strerror or err}",
                file=sys.stderr,
            )
            return EXIT_ERROR
        except KeyboardInterrupt:
            print(f"pinarm {args.command}: interrupted", file=sys.stderr)
            return 130
        except Exception as err:
            print(
                f"pinarm {args.command}: internal error ({type(err).__name__}: {err}); "
                "please report it",
                file=sys.stderr,
            )
            return EXIT_INTERNAL
        finally:
            warnings.formatwarning = saved_format


def _format_warning(message: Any, category: Any, *_: Any, **__: Any) -> str:
    return f"pinarm: warning: {speak_cli(str(message))}\n"


if __name__ == "__main__":
    sys.exit(main())
