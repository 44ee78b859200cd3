"""The study's experiments A–E on the paper's arm; each returns a frozen result with its metrics.

- A: the uncompensated arm (zero torque) from a raised pose, and its total energy (Fig. 2).
- B: pick-and-place regulation by steps, rest → pick → place (Figs. 3–6, Table 2).
- C: sinusoidal tracking (Figs. 7–8).
- D: the SMC's chattering with sign, sat and tanh switching under a sampled controller.
- E: robustness (unknown payload and a step disturbance) and fairness (a common torque limit).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.factory import label, make_controller
from pinarm.references import Sinusoid, Step
from pinarm.references.base import Reference
from pinarm.simulation import SimulationResult, simulate
from pinarm.study.analysis import measure
from pinarm.study.analysis.measure import StepFigures
from pinarm.study.config import StudyConfig
from pinarm.study.design import StudyGains
from pinarm.study.scenarios import StepDisturbance, StepSequence, controller_gains, sim_options

Progress = Callable[[str], None]
COMPARED = ("pid", "smc", "ctc")
"""The controllers of experiments B, C and E: the paper's two and the computed-torque baseline."""
SWITCHINGS = ("sign", "sat", "tanh")


@dataclass(frozen=True)
class Uncompensated:
    """Experiment A. ``energy`` and ``kinetic`` [J] per sample; ``drift`` = max |E(t) − E(0)| [J];
    ``exchanged`` = the range of the potential energy over the run [J], the drift's scale."""

    run: SimulationResult
    energy: np.ndarray
    kinetic: np.ndarray
    drift: float
    exchanged: float


@dataclass(frozen=True)
class Move:
    """One step of experiment B: from ``start`` [rad] to ``target`` [rad], set at ``t0`` [s]."""

    name: str
    t0: float
    t1: float
    start: tuple[float, ...]
    target: tuple[float, ...]


@dataclass(frozen=True)
class Regulation:
    """Experiment B: ``runs[kind]`` and ``steps[kind][k]``, the figures of move k."""

    moves: tuple[Move, ...]
    runs: dict[str, SimulationResult]
    steps: dict[str, tuple[StepFigures, ...]]


@dataclass(frozen=True)
class Tracking:
    """Experiment C: per controller kind, RMS and max error after the transient, RMS over the run
    [rad]."""

    runs: dict[str, SimulationResult]
    rms: dict[str, np.ndarray]
    max: dict[str, np.ndarray]
    rms_all: dict[str, np.ndarray]


@dataclass(frozen=True)
class Chattering:
    """Experiment D, per switching function (``"sign"``, ``"sat"``, ``"tanh"``), over the
    sliding-phase window.

    ``variation`` [N·m/s] and ``hf_share`` [-] form the chattering index; ``rms`` [rad] is the
    tracking error's RMS and ``peak`` [N·m] the peak torque in the window.
    """

    runs: dict[str, SimulationResult]
    variation: dict[str, np.ndarray]
    hf_share: dict[str, np.ndarray]
    rms: dict[str, np.ndarray]
    peak: dict[str, np.ndarray]


@dataclass(frozen=True)
class Robustness:
    """Experiment E1, per controller kind: step figures before the disturbance, the largest |e|
    after it [rad] and the final |e| [rad]."""

    runs: dict[str, SimulationResult]
    steps: dict[str, StepFigures]
    max_after: dict[str, np.ndarray]
    final: dict[str, np.ndarray]


@dataclass(frozen=True)
class Fairness:
    """Experiment E2, per controller kind: step figures, peak |τ| [N·m] and the share of time at
    the limit [-]."""

    runs: dict[str, SimulationResult]
    steps: dict[str, StepFigures]
    peak: dict[str, np.ndarray]
    saturated: dict[str, np.ndarray]


def _done(progress: Progress | None, text: str) -> None:
    if progress is not None:
        progress(text)


def run_uncompensated(
    config: StudyConfig, arm: Arm, progress: Progress | None = None
) -> Uncompensated:
    """Experiment A: zero torque from ``uncompensated.q0`` at rest."""
    c = config.uncompensated
    q0 = np.array(c.q0)
    run = simulate(
        arm,
        make_controller("none", arm),
        Step(q0),
        c.duration,
        q0=q0,
        v0=np.zeros(arm.nv),
        **sim_options(config),
    )
    kinetic = np.array([arm.kinetic_energy(q, v) for q, v in zip(run.q, run.v, strict=True)])
    potential = np.array([arm.potential_energy(q) for q in run.q])
    energy = kinetic + potential
    _done(progress, "A: zero torque")
    return Uncompensated(
        run=run,
        energy=energy,
        kinetic=kinetic,
        drift=float(np.max(np.abs(energy - energy[0]))),
        exchanged=float(np.ptp(potential)),
    )


def regulation_moves(config: StudyConfig) -> tuple[Move, ...]:
    """The two steps of experiment B: rest → pick at 0, pick → place at ``move_duration``."""
    T = config.regulation.move_duration
    p = config.poses
    return (
        Move("rest → pick", 0.0, T, p.rest, p.pick),
        Move("pick → place", T, 2 * T, p.pick, p.place),
    )


def _controller(
    kind: str, config: StudyConfig, gains: StudyGains, arm: Arm, switching: str | None = None
) -> Controller:
    return make_controller(kind, arm, **controller_gains(kind, config, gains, switching))


def _compared(
    config: StudyConfig,
    gains: StudyGains,
    arm: Arm,
    reference: Reference,
    duration: float,
    q0: np.ndarray,
    plant: Arm | None = None,
    **options: Any,
) -> Iterator[tuple[str, str, SimulationResult]]:
    """(kind, label, run) of each controller of :data:`COMPARED` from rest at ``q0``, on ``plant``
    (default: the model ``arm``), with the shared simulator settings and ``options``."""
    for kind in COMPARED:
        run = simulate(
            arm if plant is None else plant,
            _controller(kind, config, gains, arm),
            reference,
            duration,
            q0=q0,
            v0=np.zeros(arm.nv),
            **options,
            **sim_options(config),
        )
        yield kind, _name(kind, config), run


def run_regulation(
    config: StudyConfig, gains: StudyGains, arm: Arm, progress: Progress | None = None
) -> Regulation:
    """Experiment B: each controller regulates rest → pick → place by steps, the exact model."""
    moves = regulation_moves(config)
    reference = StepSequence(moves[0].start, [m.t0 for m in moves], [m.target for m in moves])
    runs: dict[str, SimulationResult] = {}
    steps: dict[str, tuple[StepFigures, ...]] = {}
    band = config.metrics.settling_band
    rest = np.array(config.poses.rest)
    for kind, name, run in _compared(config, gains, arm, reference, moves[-1].t1, rest):
        runs[kind] = run
        steps[kind] = tuple(
            measure.step_figures(
                run.t,
                run.q,
                m.t0,
                m.t1 if k + 1 < len(moves) else np.inf,
                np.array(m.start),
                np.array(m.target),
                band,
            )
            for k, m in enumerate(moves)
        )
        _done(progress, f"B: {name} rest → pick → place")
    return Regulation(moves=moves, runs=runs, steps=steps)


def run_tracking(
    config: StudyConfig, gains: StudyGains, arm: Arm, progress: Progress | None = None
) -> Tracking:
    """Experiment C: each controller tracks the sinusoid from rest at its starting point."""
    c = config.tracking
    reference = Sinusoid(c.amplitude, c.frequency, offset=c.offset, phase=c.phase)
    q0 = np.array(reference(0.0)[0], dtype=float)
    runs: dict[str, SimulationResult] = {}
    rms: dict[str, np.ndarray] = {}
    largest: dict[str, np.ndarray] = {}
    rms_all: dict[str, np.ndarray] = {}
    for kind, name, run in _compared(config, gains, arm, reference, c.duration, q0):
        runs[kind] = run
        rms[kind] = measure.rms_error(run.t, run.e, after=c.transient)
        largest[kind] = measure.max_error(run.t, run.e, after=c.transient)
        rms_all[kind] = measure.rms_error(run.t, run.e)
        _done(progress, f"C: {name} sinusoid")
    return Tracking(runs=runs, rms=rms, max=largest, rms_all=rms_all)


def run_chattering(
    config: StudyConfig, gains: StudyGains, arm: Arm, progress: Progress | None = None
) -> Chattering:
    """Experiment D: the SMC with each switching function on rest → pick, a sampled controller."""
    c = config.chattering
    runs: dict[str, SimulationResult] = {}
    variations: dict[str, np.ndarray] = {}
    shares: dict[str, np.ndarray] = {}
    rms: dict[str, np.ndarray] = {}
    peak: dict[str, np.ndarray] = {}
    for switching in SWITCHINGS:
        run = simulate(
            arm,
            _controller("smc", config, gains, arm, switching),
            Step(np.array(config.poses.pick)),
            c.duration,
            dt=c.dt,
            q0=np.array(config.poses.rest),
            v0=np.zeros(arm.nv),
            integrator=config.simulation.integrator,
            control_dt=c.control_dt,
        )
        variation, share = measure.chattering(run.t, run.tau, c.cutoff, after=c.window_start)
        runs[switching] = run
        variations[switching] = variation
        shares[switching] = share
        rms[switching] = measure.rms_error(run.t, run.e, after=c.window_start)
        peak[switching] = measure.peak_torque(run.t, run.tau, after=c.window_start)
        _done(progress, f"D: {label('smc', switching)} at {1e3 * c.control_dt:g} ms control period")
    return Chattering(runs=runs, variation=variations, hf_share=shares, rms=rms, peak=peak)


def run_robustness(
    config: StudyConfig, gains: StudyGains, arm: Arm, progress: Progress | None = None
) -> Robustness:
    """Experiment E1: rest → pick on a plant with an unknown payload and a step disturbance."""
    c = config.robustness
    plant = arm.with_payload(c.payload)
    disturbance = StepDisturbance(c.disturbance, c.disturbance_time)
    pick, rest = np.array(config.poses.pick), np.array(config.poses.rest)
    runs: dict[str, SimulationResult] = {}
    steps: dict[str, StepFigures] = {}
    max_after: dict[str, np.ndarray] = {}
    final: dict[str, np.ndarray] = {}
    compared = _compared(
        config, gains, arm, Step(pick), c.duration, rest, plant, disturbance=disturbance
    )
    for kind, name, run in compared:
        runs[kind] = run
        steps[kind] = measure.step_figures(
            run.t, run.q, 0.0, c.disturbance_time, rest, pick, config.metrics.settling_band
        )
        max_after[kind] = measure.max_error(run.t, run.e, after=c.disturbance_time)
        final[kind] = np.abs(run.e[-1])
        _done(progress, f"E1: {name} with a {c.payload:g} kg payload and a disturbance")
    return Robustness(runs=runs, steps=steps, max_after=max_after, final=final)


def run_fairness(
    config: StudyConfig, gains: StudyGains, arm: Arm, progress: Progress | None = None
) -> Fairness:
    """Experiment E2: rest → pick with every controller under the same torque limit."""
    c = config.fairness
    limit = np.array(gains.torque_limit)
    pick, rest = np.array(config.poses.pick), np.array(config.poses.rest)
    runs: dict[str, SimulationResult] = {}
    steps: dict[str, StepFigures] = {}
    peak: dict[str, np.ndarray] = {}
    saturated: dict[str, np.ndarray] = {}
    compared = _compared(config, gains, arm, Step(pick), c.duration, rest, torque_limit=limit)
    for kind, name, run in compared:
        runs[kind] = run
        steps[kind] = measure.step_figures(
            run.t, run.q, 0.0, np.inf, rest, pick, config.metrics.settling_band
        )
        peak[kind] = measure.peak_torque(run.t, run.tau)
        saturated[kind] = np.mean(np.abs(run.tau) >= limit * (1 - 1e-9), axis=0)
        _done(progress, f"E2: {name} under a {limit[0]:g} / {limit[1]:g} N·m limit")
    return Fairness(runs=runs, steps=steps, peak=peak, saturated=saturated)


def _name(kind: str, config: StudyConfig) -> str:
    """The progress line's name of a controller kind (the report's label)."""
    return label(kind, config.smc.switching if kind == "smc" else None)
