"""The jobs of a ``pinarm sweep`` config: one sweep (or gain search) per controller kind."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinarm.analytic import PAPER
from pinarm.arm import Arm
from pinarm.arm.load import PathLike, load_arm
from pinarm.cli.arm_options import section_options
from pinarm.cli.task import Task, build_task
from pinarm.controllers import gains as rules
from pinarm.controllers.base import Controller
from pinarm.controllers.factory import check_kind, default_gains, label, make_controller
from pinarm.errors import ConfigurationError
from pinarm.sweep.config import space_from_config
from pinarm.sweep.space import Space
from pinarm.tuning.search import SearchResult, search_gains

if TYPE_CHECKING:
    from pinarm.sweep.result import SweepResult
    from pinarm.sweep.run import Progress

PAPER_GRAVITY = PAPER.g
"""The paper's g [m/s²] (:data:`pinarm.analytic.PAPER`), the default gravity of its arm in a sweep
(as in ``pinarm compare``)."""


class Job:
    """One controller kind's sweep or gain search, ready to run.

    Attributes:
        kind: ``"pid"``, ``"smc"`` or ``"ctc"``.
        label: its display name.
        size: rollouts it will run.
        search: the ``[search.<kind>]`` table, or ``None`` for a sweep.
        found: after a search, what it found.
    """

    def __init__(
        self,
        kind: str,
        arm: Arm,
        controller: Controller,
        task: Task,
        options: dict[str, Any],
        space: Space | None,
        search: Mapping[str, Any] | None,
        search_options: Mapping[str, Any],
    ) -> None:
        self.kind, self.arm, self.controller, self.task = kind, arm, controller, task
        self.label = label(kind, getattr(controller, "switching", None))
        self.options, self.space, self.search = options, space, search
        self.search_options = dict(search_options)
        self.found: SearchResult | None = None
        if search is not None:
            population = int(self.search_options.get("population", 16))
            self.size = population * int(self.search_options.get("generations", 20))
        else:
            self.size = space.size if space is not None else 1

    def run(
        self,
        *,
        progress: Progress | None,
        scheduler: str | None,
        workers: int | None,
        num_threads: int | None = None,
    ) -> SweepResult:
        """Run it; returns the :class:`~pinarm.sweep.SweepResult` (a search's history)."""
        from pinarm.sweep import sweep

        common = {"q0": self.task.start, "progress": progress, "scheduler": scheduler,
                  "workers": workers, "num_threads": num_threads, **self.options}  # fmt: skip
        if self.search is None:
            return sweep(
                self.arm, self.controller, self.task.reference, self.task.duration,
                space=self.space, **common,
            )  # fmt: skip
        s = self.search
        objective = s["objective"] if "objective" in s else dict(s["target"])
        bounds = {k: (float(v[0]), float(v[1])) for k, v in dict(s["bounds"]).items()}
        self.found = search_gains(
            self.arm, self.controller, self.task.reference, self.task.duration,
            bounds=bounds, objective=objective, constraints=dict(s.get("constraints", {})),
            **self.search_options, **common,
        )  # fmt: skip
        return self.found.history

    @property
    def best_gains(self) -> dict[str, np.ndarray]:
        """The gains a search found ({} for a sweep)."""
        return {} if self.found is None else self.found.gains

    def describe(self, result: SweepResult) -> str:
        """One line on the job's outcome for sweep.html."""
        text = result.summary(self.label).line()
        if self.found is not None:
            gains = "; ".join(
                f"{k} = {np.round(v, 4).tolist()}" for k, v in self.found.gains.items()
            )
            text += (
                f"; best gains {gains} (cost {self.found.cost:.3g}, "
                f"{'feasible' if self.found.feasible else 'violates a constraint'})"
            )
        if result.lost:
            text += f"; {len(result.lost)} chunk(s) lost: {result.lost[0]}"
        return text


def build_jobs(
    config: Mapping[str, Mapping[str, Any]],
    folder: Path,
    flags: Mapping[str, Any] | None = None,
) -> list[Job]:
    """The jobs of a checked config (:func:`pinarm.sweep.config.check_config`).

    Args:
        config: the sections.
        folder: the config file's folder (a relative ``urdf`` is read from there).
        flags: the loading options given on the command line (``arm`` for ``--arm``, and
            :func:`~pinarm.load_arm`'s keywords); each replaces the ``[arm]`` key of that name.
    """
    arm = _arm(config["arm"], folder, flags or {})
    t = config["task"]
    task = build_task(
        arm, t.get("reference", "step"), start=t.get("start"), target=t.get("target"),
        place=t.get("place"), amplitude=t.get("amplitude", 0.3),
        frequency=t.get("frequency", 0.5), duration=t.get("duration"),
    )  # fmt: skip
    sim = dict(config["simulation"])
    c = config["controllers"]
    kinds = list(c.get("kinds", ["smc"]))
    space = space_from_config(config["space"])
    search = config["search"]
    searched = [k for k in ("pid", "smc", "ctc") if k in search]
    if search and not searched:
        raise ConfigurationError("[search]: add a [search.<kind>] table (e.g. [search.pid])")
    options: dict[str, Any] = {k: sim[k] for k in ("dt", "integrator", "control_dt") if k in sim}
    if "torque_limit" in sim:
        options["torque_limit"] = sim["torque_limit"]
    if "metrics" in config["sweep"]:
        options["metrics"] = list(config["sweep"]["metrics"])
    if "chunk" in config["sweep"]:
        options["chunk"] = int(config["sweep"]["chunk"])
    period = float(sim.get("control_dt") or sim.get("dt", 1e-3))
    search_options = {
        k: search[k] for k in ("population", "generations", "seed", "sigma") if k in search
    }
    jobs = []
    for kind in kinds:
        check_kind(kind)
        if search and kind not in searched:
            continue
        gains = default_gains(
            arm, kind, float(c.get("bandwidth", rules.DEFAULT_BANDWIDTH)),
            largest_step=task.largest_step, control_period=period,
        )  # fmt: skip
        given = dict(c.get(kind, {}))
        unknown = [k for k in given if k not in gains]
        if unknown:
            raise ConfigurationError(
                f"[controllers.{kind}]: {', '.join(map(repr, unknown))} is not a gain of "
                f"{kind}; its gains are {', '.join(gains)}"
            )
        gains.update(given)
        if kind == "smc" and "switching" in c:
            gains["switching"] = c["switching"]
        controller = make_controller(kind, arm, **gains)
        jobs.append(
            Job(kind, arm, controller, task, options, space, search.get(kind), search_options)
        )
    if not jobs:
        raise ConfigurationError("[controllers] kinds: name at least one of pid, smc, ctc")
    return jobs


def _arm(section: Mapping[str, Any], folder: Path, flags: Mapping[str, Any]) -> Arm:
    if "robot" in section and "urdf" in section:
        raise ConfigurationError("[arm]: give robot or urdf, not both")
    robot = section.get("robot", "paper")
    if not isinstance(robot, str) or not isinstance(section.get("urdf", ""), str):
        raise ConfigurationError("[arm]: robot and urdf must be strings")
    source: PathLike | None
    if flags.get("arm") is not None:
        source = flags["arm"]
    elif "urdf" in section:
        source = folder / str(section["urdf"])
    else:
        source = None if robot == "paper" else str(robot)
    options = section_options(section, folder)
    options.update({k: v for k, v in flags.items() if k != "arm" and v is not None})
    if source is None:  # the paper's arm: the paper's gravity unless told otherwise
        options.setdefault("gravity", PAPER_GRAVITY)
    return load_arm(source, **options)
