"""Progress lines on a terminal: only when stderr is a TTY, quiet otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class TerminalProgress:
    """Print ``[k/n] text (elapsed)`` lines to a stream that is a terminal; do nothing otherwise.

    Args:
        total: the number of steps expected.
        stream: where to write; default ``sys.stderr``.
        enabled: force on or off; default: on if ``stream`` is a TTY.
    """

    def __init__(
        self, total: int, stream: TextIO | None = None, enabled: bool | None = None
    ) -> None:
        self.total = total
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.count = 0
        self._start = time.perf_counter()

    def __call__(self, text: str) -> None:
        """Report that one more step finished."""
        self.count += 1
        if self.enabled:
            elapsed = time.perf_counter() - self._start
            width = len(str(self.total))
            print(
                f"pinarm compare: [{self.count:>{width}}/{self.total}] {text} ({elapsed:.1f} s)",
                file=self.stream,
                flush=True,
            )
