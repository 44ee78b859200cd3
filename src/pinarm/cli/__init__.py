"""The ``pinarm`` command line.

Every subcommand turns a :class:`~pinarm.errors.PinarmError` (and any other failure) into one line
on stderr and a non-zero exit status: no traceback reaches the user. An unknown option is reported
by the subcommand that got it, and the library's messages name flags (``--package-dir DIR``), not
Python arguments (``package_dirs=[...]``).
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from pinarm.cli._shared import CommandParser, speak_cli
from pinarm.cli.animate import add as _add_animate
from pinarm.cli.check import add as _add_check
from pinarm.cli.compare import add_compare
from pinarm.cli.excite import add as _add_excite
from pinarm.cli.identify import add as _add_identify
from pinarm.cli.info import add as _add_info
from pinarm.cli.simulate import add as _add_simulate
from pinarm.cli.sweep import add as _add_sweep
from pinarm.errors import PinarmError

EXIT_ERROR = 2
EXIT_INTERNAL = 3
EXIT_PIPE = 141
"""The status of a command whose output pipe closed (128 + SIGPIPE, as the shell's tools)."""

MAX_MESSAGE = 300
"""The length [characters] past which an error line's long words (paths, names from a file)
are shortened; the line itself is never cut: its numbers and its fix stay (long lists are
already shortened where they are made, "… and N more", :func:`pinarm.errors.listing`)."""

_LONG_WORD = re.compile(r"\S{61,}")


COMMANDS: list[Callable[[Any], None]] = [
    _add_info,
    add_compare,
    _add_simulate,
    _add_animate,
    _add_sweep,
    _add_excite,
    _add_identify,
    _add_check,
]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = CommandParser(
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
            status = int(args.run(args))
            sys.stdout.flush()  # a closed pipe shows here, not at exit
            return status
        except PinarmError as err:
            _error(args.command, speak_cli(str(err)))
            return EXIT_ERROR
        except BrokenPipeError:  # `pinarm info | head`: the reader left; stop quietly
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_PIPE
        except OSError as err:  # a file the user named cannot be written or read
            where = f"{err.filename}: " if err.filename else ""
            _error(args.command, f"{where}{err.strerror or err}")
            return EXIT_ERROR
        except KeyboardInterrupt:
            print(f"pinarm {args.command}: interrupted", file=sys.stderr)
            return 130
        except Exception as err:
            _error(
                args.command, f"{type(err).__name__}: {err}", "internal error", "; please report it"
            )
            return EXIT_INTERNAL
        finally:
            warnings.formatwarning = saved_format


def one_line(message: str, limit: int = MAX_MESSAGE) -> str:
    """``message`` on one line (whitespace runs become one space). Past ``limit`` characters,
    each word of more than 60 characters that is not a path (a name read from a file) is
    shortened to its start and end; nothing else is cut, so what is wrong, the file, every
    number and the fix stay."""
    text = " ".join(message.split())
    if len(text) <= limit:
        return text
    return _LONG_WORD.sub(lambda m: _shorten(m.group(0)), text)


def _shorten(word: str) -> str:
    if "/" in word or word.replace(".", "").isdigit():
        return word  # a path the user gave, or a number
    return word[:36] + "…" + word[-20:]


def _error(command: str, message: str, kind: str = "error", tail: str = "") -> None:
    head = f"pinarm {command}: {kind}: "
    line = head + one_line(message, max(MAX_MESSAGE - len(head) - len(tail), 0)) + tail
    try:
        print(line, file=sys.stderr)
    except OSError:  # stderr is gone too
        pass


def _format_warning(message: Any, category: Any, *_: Any, **__: Any) -> str:
    return f"pinarm: warning: {one_line(speak_cli(str(message)), 4 * MAX_MESSAGE)}\n"


if __name__ == "__main__":
    sys.exit(main())
