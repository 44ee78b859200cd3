"""Catch what C++ libraries (urdfdom, assimp) print on the process's stderr.

urdfdom reports a malformed element by printing ``Error: …`` to file descriptor 2 and carrying on
without it. pinarm catches that text around each call into Pinocchio's parsers, so that it becomes
a :class:`~pinarm.errors.URDFError` or a warning instead of raw C++ output on the user's terminal.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field


@dataclass
class Captured:
    """The text printed on stderr while the context was active (set when it exits)."""

    text: str = ""
    lines: list[str] = field(default_factory=list)

    @property
    def errors(self) -> list[str]:
        """The lines that report an error (``Error: …``), without the ``at line …`` locations."""
        return [line.split(":", 1)[1].strip() for line in self.lines if line.startswith("Error")]


@contextlib.contextmanager
def captured_stderr() -> Iterator[Captured]:
    """Redirect file descriptor 2 to a temporary file for the duration of the block.

    Where the descriptor cannot be redirected (no fd 2), nothing is captured.
    """
    result = Captured()
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):
        yield result
        return
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield result
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            result.text = sink.read().decode(errors="replace")
            result.lines = [line.strip() for line in result.text.splitlines() if line.strip()]
