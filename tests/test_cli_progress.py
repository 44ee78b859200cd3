"""The commands' one progress printer: a bar redrawn in place or a line per step, on a terminal only."""

from __future__ import annotations

import io

from pinarm.cli.progress import WIDTH, ProgressBar


class Terminal(io.StringIO):
    """A text stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_the_bar_redraws_in_place_and_counts_across_jobs() -> None:
    """Two jobs of 60 and 40 rollouts fill one bar of 100; every draw starts with a carriage
    return, and close() ends the line once."""
    out = Terminal()
    bar = ProgressBar(100, "pinarm sweep", "rollouts", stream=out)
    bar(30, 60)
    bar(60, 60)
    bar.next_job(60)
    bar(40, 40)
    bar.close()
    bar.close()
    draws = out.getvalue().split("\r")[1:]
    assert len(draws) == 3 and out.getvalue().endswith(" \n")
    assert draws[0].startswith(
        f"pinarm sweep: [{'#' * (WIDTH * 30 // 100)}{'-' * (WIDTH - 9)}] 30/100"
    )
    assert "100/100 rollouts" in draws[2] and f"[{'#' * WIDTH}]" in draws[2]


def test_lines_per_step_and_a_total_taken_from_the_callback() -> None:
    """step() prints [k/n] lines; a bar made with total 0 takes the callback's total."""
    out = Terminal()
    runs = ProgressBar(12, "pinarm compare", "runs", stream=out)
    runs.step("PID step")
    runs.step("SMC step")
    lines = out.getvalue().splitlines()
    assert [line.split(" (")[0] for line in lines] == [
        "pinarm compare: [ 1/12] PID step",
        "pinarm compare: [ 2/12] SMC step",
    ]
    frames = ProgressBar(0, "pinarm animate", "frames", stream=(film := Terminal()))
    frames(5, 50)
    assert "5/50 frames" in film.getvalue()


def test_nothing_is_printed_when_the_stream_is_not_a_terminal() -> None:
    """Redirected to a file, the printer stays quiet (and forcing it on prints)."""
    quiet = io.StringIO()
    bar = ProgressBar(10, stream=quiet)
    bar(5, 10)
    bar.step("x")
    bar.close()
    assert quiet.getvalue() == ""
    forced = io.StringIO()
    ProgressBar(10, stream=forced, enabled=True)(5, 10)
    assert "5/10 rollouts" in forced.getvalue()
