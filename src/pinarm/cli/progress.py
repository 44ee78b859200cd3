"""The commands' progress on stderr, one printer: only when the stream is a terminal, quiet otherwise.

``pinarm sweep`` redraws a bar in place (``[#####-----] 1200/5000 rollouts, 850/s, ETA 4 s``),
``pinarm animate`` counts frames the same way, and ``pinarm compare`` prints one line per finished
run (``[3/12] PID step (4.2 s)``). The library never prints: its long calls take a ``progress``
callback, ``(done, total)`` (:func:`pinarm.sweep.sweep`, :func:`pinarm.viz.save_video`) or
``(text)`` (:func:`pinarm.study.run_study`), and these are the CLI's callbacks.
"""

from __future__ import annotations

import math
import sys
import time
from typing import TextIO

WIDTH = 30
"""The bar's width [characters]."""


class ProgressBar:
    """A command's progress over ``total`` steps of ``unit`` (``"rollouts"``, ``"frames"``, ``"runs"``).

    Call it with ``(done, total)`` to redraw the bar in place, or :meth:`step` with a text to print
    one line per finished step. :meth:`next_job` shifts the count for a command that runs several
    jobs (each reporting from 0) into one bar; :meth:`close` ends the bar's line.

    Args:
        total: the steps expected; 0 takes it from the first callback's ``total``.
        command: the line's prefix (``"pinarm sweep"``).
        unit: what a step is, in the plural.
        stream: where to write; default ``sys.stderr``.
        enabled: force on or off; default: on if ``stream`` is a terminal.
    """

    def __init__(
        self,
        total: int,
        command: str = "pinarm sweep",
        unit: str = "rollouts",
        *,
        stream: TextIO | None = None,
        enabled: bool | None = None,
    ) -> None:
        self.total, self.command, self.unit = int(total), command, unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.base = 0
        self.count = 0
        self.start = time.perf_counter()
        self._drawn = False

    def __call__(self, done: int, _total: int | None = None) -> None:
        """``done`` steps of the current job finished: redraw the bar."""
        if not self.enabled:
            return
        if self.total == 0 and _total:
            self.total = int(_total)
        n = self.base + done
        elapsed = max(time.perf_counter() - self.start, 1e-9)
        rate = n / elapsed
        eta = (self.total - n) / rate if rate > 0 else math.inf
        filled = int(WIDTH * min(n, self.total) / max(self.total, 1))
        bar = "#" * filled + "-" * (WIDTH - filled)
        eta_text = f"{eta:.0f} s" if math.isfinite(eta) else "?"
        print(
            f"\r{self.command}: [{bar}] {n}/{self.total} {self.unit}, {rate:.0f}/s, ETA {eta_text} ",
            end="",
            file=self.stream,
            flush=True,
        )
        self._drawn = True

    def step(self, text: str) -> None:
        """One more step finished: a line ``command: [k/n] text (elapsed s)``."""
        self.count += 1
        if self.enabled:
            elapsed = time.perf_counter() - self.start
            width = len(str(self.total))
            print(
                f"{self.command}: [{self.count:>{width}}/{self.total}] {text} ({elapsed:.1f} s)",
                file=self.stream,
                flush=True,
            )

    def next_job(self, size: int) -> None:
        """A job of ``size`` steps finished: later counts start after it."""
        self.base += size

    def close(self) -> None:
        """End the bar's line (nothing when no bar was drawn)."""
        if self.enabled and self._drawn:
            print(file=self.stream, flush=True)
            self._drawn = False
