"""The study's animations: the arm moving in experiments A, B, C and E1, one HTML page each.

Each page is a :mod:`pinarm.viz` recording of the very runs the report's figures show, written next
to ``report.html`` and linked from it; it plays offline from ``file://`` like the report (meshcat's
viewer is inlined). The comparisons show the paper's pair, PID and SMC, side by side on one clock
(PID left), in the colors of the report's figures. Every page plays in real time at ``[output] fps``; a 20 s two-arm page of the paper's
arm is about 1.7 MB. ``[output] animations = false`` (or ``pinarm compare --no-animations``)
writes none.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from pinarm.arm import Arm
from pinarm.simulation import SimulationResult
from pinarm.study.runner import StudyResults
from pinarm.style import CONTROLLER_STYLES, RGB

ANIMATIONS = (
    "animation_A_uncompensated.html",
    "animation_B_pid_vs_smc.html",
    "animation_C_sine.html",
    "animation_E_robustness.html",
)
"""The pages a run writes when ``[output] animations`` is on, in the report's order."""


@dataclass(frozen=True)
class AnimationFile:
    """A written animation page.

    Attributes:
        name: the file name (one of :data:`ANIMATIONS`), relative to the report.
        title: the page's title, also the link's text in the report.
        caption: a sentence for the report: what the page shows.
        path: where the page was written.
    """

    name: str
    title: str
    caption: str
    path: Path


@dataclass(frozen=True)
class _Page:
    title: str
    caption: str
    runs: list[tuple[Arm, SimulationResult, str]]
    controllers: tuple[str, ...] = ()
    reference: bool = True

    @property
    def colors(self) -> list[RGB]:
        """Each run's color in the report's figures (PID red, SMC blue), by controller kind."""
        return [CONTROLLER_STYLES[kind].rgb for kind in self.controllers]


PAIR = ("pid", "smc")
"""The paper's pair, the controller kinds the comparison pages show (PID left)."""


def _pair(r: StudyResults, runs: dict[str, SimulationResult]) -> list[tuple[str, SimulationResult]]:
    """(label, run) of the paper's pair, PID then SMC, from an experiment's runs by kind."""
    return [(r.label(kind), runs[kind]) for kind in PAIR]


def _uncompensated(r: StudyResults, arm: Arm) -> _Page:
    c = r.config.uncompensated
    return _Page(
        title=f"Experiment A: the arm without control (zero torque), released from "
        f"{list(c.q0)} rad",
        caption=f"the double pendulum swings for {c.duration:g} s and never settles.",
        runs=[(arm, r.uncompensated.run, r.label("none"))],
        reference=False,
    )


def _regulation(r: StudyResults, arm: Arm) -> _Page:
    pair = _pair(r, r.regulation.runs)
    place = r.regulation.moves[1].t0
    return _Page(
        title=f"Experiment B: rest → pick, then → place at t = {place:g} s: "
        + " vs ".join(name for name, _ in pair),
        caption="the two controllers side by side on one clock, with the desired end-effector "
        "position (green) and each end effector's path.",
        runs=[(arm, run, name) for name, run in pair],
        controllers=PAIR,
    )


def _tracking(r: StudyResults, arm: Arm) -> _Page:
    c = r.config.tracking
    pair = _pair(r, r.tracking.runs)
    return _Page(
        title=f"Experiment C: sinusoidal tracking at {list(c.frequency)} Hz: "
        + " vs ".join(name for name, _ in pair),
        caption=f"{c.duration:g} s of tracking from rest on the reference, side by side.",
        runs=[(arm, run, name) for name, run in pair],
        controllers=PAIR,
    )


def _robustness(r: StudyResults, arm: Arm) -> _Page:
    c = r.config.robustness
    plant = arm.with_payload(c.payload)
    pair = _pair(r, r.robustness.runs)
    return _Page(
        title=f"Experiment E1: rest → pick with an unknown {c.payload:g} kg payload and a "
        f"{list(c.disturbance)} N·m disturbance from t = {c.disturbance_time:g} s: "
        + " vs ".join(name for name, _ in pair),
        caption="the plant carries the payload at the end effector (not drawn; the controllers' "
        "model lacks it).",
        runs=[(plant, run, f"{name}, plant +{c.payload:g} kg") for name, run in pair],
        controllers=PAIR,
    )


PAGES: dict[str, Callable[[StudyResults, Arm], _Page]] = dict(
    zip(ANIMATIONS, (_uncompensated, _regulation, _tracking, _robustness), strict=True)
)


def write_animations(results: StudyResults, folder: str | Path) -> list[AnimationFile]:
    """Record and write every page of :data:`ANIMATIONS` into ``folder`` (which must exist).

    Returns:
        The pages written, in the report's order.
    """
    from pinarm.viz import record, record_comparison  # meshcat: loaded only to write pages

    fps = results.config.output.fps
    arm = results.arm
    written = []
    for name, make in PAGES.items():
        page = make(results, arm)
        if len(page.runs) == 1:
            plant, run, label = page.runs[0]
            reference = None if page.reference else False  # None: the run's own q_ref
            recording = record(
                plant, run, fps=fps, label=label, title=page.title, reference=reference
            )
        else:
            recording = record_comparison(
                page.runs, fps=fps, reference=page.reference, title=page.title, colors=page.colors
            )
        path = recording.save(Path(folder) / name)
        written.append(AnimationFile(name=name, title=page.title, caption=page.caption, path=path))
    return written
