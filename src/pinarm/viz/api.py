"""``record`` and ``record_comparison``: a simulation (or arrays of t and q) to a :class:`Recording`."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.factory import kind_of
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.style import CONTROLLER_COLORS
from pinarm.style import RUN_TINTS as TINTS
from pinarm.viz.build import Run, build
from pinarm.viz.panel import signals_of
from pinarm.viz.recording import Recording
from pinarm.viz.sampling import check_rate, trajectory


def record(
    arm: Arm,
    trajectory_or_t: Any,
    q: npt.ArrayLike | None = None,
    *,
    fps: float = 30.0,
    speed: float = 1.0,
    reference: npt.ArrayLike | bool | None = None,
    label: str | None = None,
    title: str | None = None,
) -> Recording:
    """Record an animation of ``arm`` along a trajectory, for a static page or a live viewer.

    Args:
        arm: the arm to show (its visual geometry; no collision meshes).
        trajectory_or_t: a result with ``.t`` [s] and ``.q`` (and optionally ``.q_ref``), such as
            a ``SimulationResult``; or the sample times, shape (N,) [s], with ``q``.
        q: configurations, shape (N, nq), when ``trajectory_or_t`` is the time array.
        fps: display rate [frames/s], 30–60; frames are interpolated from the samples.
        speed: simulated seconds per displayed second (1 plays in real time, 0.5 in slow motion).
        reference: desired configurations on the same time base, shape (N, nq) (or (N, nv) joint
            offsets from the neutral pose); ``None`` takes the result's ``q_ref`` if it has one;
            ``False`` shows no reference. The page marks the desired end-effector position and
            draws its path.
        label: the legend's name for the run (default: the arm's name and the result's controller).
        title: the page title (default ``"pinarm: <arm name>"``).

    Returns:
        The :class:`Recording`; ``.save("arm.html")`` writes the page.

    Examples:
        One second of the paper's arm left to gravity, at 30 frames/s in real time:

        >>> import tempfile, pinarm, pinarm.viz
        >>> arm = pinarm.load_arm()
        >>> result = pinarm.simulate(arm, pinarm.ZeroTorque(), None, duration=1.0)
        >>> rec = pinarm.viz.record(arm, result)
        >>> rec.frames, rec.duration, rec.legend[0].label
        (31, 1.0, 'two_link: zero torque')
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     print(rec.save(f"{folder}/fall.html").name)
        fall.html
    """
    fps, speed = check_rate(fps, speed)
    run = _run(arm, trajectory_or_t, q, reference, label, tint=None)
    return build([run], fps=fps, speed=speed, title=title or f"pinarm: {arm.name}")


def record_comparison(
    runs: Sequence[tuple[Arm, Any, str]],
    *,
    fps: float = 30.0,
    speed: float = 1.0,
    reference: bool = True,
    title: str | None = None,
    colors: Sequence[Sequence[float]] | None = None,
) -> Recording:
    """Record several runs side by side on one clock: offset along x, tinted and labelled.

    Args:
        runs: ``(arm, result, label)`` for each run; ``result`` has ``.t``, ``.q`` and optionally
            ``.q_ref`` (a ``SimulationResult``).
        fps: display rate [frames/s], 30–60.
        speed: simulated seconds per displayed second.
        reference: show each run's reference marker and path (from its ``q_ref``).
        title: the page title (default: the labels joined by " vs ").
        colors: one RGB color in [0, 1] per run, for its tint, path and legend swatch; default
            the study's color of each result's controller (PID red, SMC blue, as in the
            report's figures; :mod:`pinarm.style`) and a fixed palette for other runs.

    Examples:
        The paper's arm left to gravity next to the same arm held by a PID, on one clock:

        >>> import pinarm, pinarm.viz
        >>> arm = pinarm.load_arm()
        >>> fall = pinarm.simulate(arm, pinarm.ZeroTorque(), None, duration=1.0)
        >>> held = pinarm.simulate(arm, pinarm.PID(kp=100.0, ki=0.0, kd=20.0), None, duration=1.0)
        >>> rec = pinarm.viz.record_comparison([(arm, fall, "let go"), (arm, held, "PID")])
        >>> rec.title, [entry.label for entry in rec.legend]
        ('let go vs PID', ['let go', 'PID'])
    """
    fps, speed = check_rate(fps, speed)
    if not runs:
        raise ConfigurationError("runs: give at least one (arm, result, label)")
    tints = _colors(colors, len(runs), [getattr(item[1], "controller", "") for item in runs])
    checked = []
    for i, item in enumerate(runs):
        if len(item) != 3:
            raise ConfigurationError(
                f"runs[{i}]: expected (arm, result, label), got {len(item)} items"
            )
        arm, result, label = item
        ref = None if reference else False
        checked.append(_run(arm, result, None, ref, str(label), tint=tints[i]))
    name = title or " vs ".join(r.label for r in checked)
    return build(checked, fps=fps, speed=speed, title=name)


def _colors(
    colors: Sequence[Sequence[float]] | None, n: int, controllers: Sequence[object] = ()
) -> list[tuple[float, float, float]]:
    """One RGB tint per run: the given colors, checked; or by default the study's color of each
    run's controller kind (:data:`pinarm.style.CONTROLLER_COLORS`, by the result's
    ``controller`` name), and the tints of :data:`pinarm.style.RUN_TINTS` not taken yet for the
    others (and for a second run of the same kind)."""
    if colors is None:
        chosen: list[tuple[float, float, float] | None] = []
        for name in [*controllers, *[""] * (n - len(controllers))][:n]:
            kind = kind_of(name) if isinstance(name, str) else None
            color = CONTROLLER_COLORS.get(kind) if kind else None
            chosen.append(color if color not in chosen else None)
        spare = iter([t for t in TINTS if t not in chosen] * n)
        return [c if c is not None else next(spare) for c in chosen]
    rgb = np.asarray(colors, dtype=float)
    if rgb.shape != (n, 3):
        raise ShapeError("colors", (n, 3), rgb.shape)
    if not np.isfinite(rgb).all() or rgb.min() < 0 or rgb.max() > 1:
        raise ConfigurationError(f"colors: expected RGB values in [0, 1], got {rgb.tolist()}")
    return [(float(r), float(g), float(b)) for r, g, b in rgb]


def _run(
    arm: Arm,
    trajectory_or_t: Any,
    q: npt.ArrayLike | None,
    reference: npt.ArrayLike | bool | None,
    label: str | None,
    tint: tuple[float, float, float] | None,
) -> Run:
    if not isinstance(arm, Arm):
        raise ConfigurationError(
            f"arm: expected a pinarm.Arm (see pinarm.load_arm), got {type(arm).__name__}"
        )
    if hasattr(trajectory_or_t, "t") and hasattr(trajectory_or_t, "q"):
        if q is not None:
            raise ConfigurationError("q: give either a result with .t and .q, or t and q, not both")
        result = trajectory_or_t
        configurations = getattr(result, "configuration", None)
        t, qs = trajectory(result.t, _configurations(arm, result.q, configurations), arm.nq)
        if reference is None:
            reference = getattr(result, "q_ref", None)
        controller = getattr(result, "controller", None)
    else:
        result = None
        if q is None:
            raise ConfigurationError("q: required when the second argument is an array of times")
        t, qs = trajectory(trajectory_or_t, _configurations(arm, q, None), arm.nq)
        controller = None
    q_ref = None if reference is None or reference is False else _reference(arm, reference, t.size)
    if label is None:
        label = f"{arm.name}: {controller}" if controller else arm.name
    joints = [arm.model.names[j] for j in range(1, arm.model.njoints) if arm.model.nvs[j] > 0]
    units = {
        "position": arm.position_units,
        "velocity": arm.velocity_units,
        "effort": arm.effort_units,
    }
    signals = signals_of(result, t, qs, arm.nv, joints, units)
    return Run(arm=arm, t=t, q=qs, q_ref=q_ref, label=label, tint=tint, signals=signals)


def _configurations(
    arm: Arm, q: npt.ArrayLike, configurations: npt.ArrayLike | None
) -> npt.ArrayLike:
    """Configurations (N, nq): ``configurations`` when given, else ``q``, whose rows of joint
    positions (N, nv) become configurations when nq ≠ nv."""
    if configurations is not None:
        return configurations
    rows = np.asarray(q, dtype=float)
    if arm.nq != arm.nv and rows.ndim == 2 and rows.shape[1] == arm.nv:
        return np.array([arm.configuration(r) for r in rows]).reshape(len(rows), arm.nq)
    return q


def _reference(arm: Arm, reference: npt.ArrayLike, n: int) -> np.ndarray:
    """Reference configurations (n, nq); joint coordinates (n, nv) become configurations by
    :meth:`Arm.configuration`."""
    ref = np.asarray(reference, dtype=float)
    if ref.ndim == 1:
        ref = np.broadcast_to(ref, (n, ref.size))
    if ref.ndim == 2 and ref.shape == (n, arm.nq):
        out = np.array(ref)
    elif ref.ndim == 2 and ref.shape == (n, arm.nv):
        out = np.array([arm.configuration(r) for r in ref])
    else:
        raise ShapeError("reference", (n, arm.nq), ref.shape)
    _, out = trajectory(np.arange(n, dtype=float), out, arm.nq, "reference")
    return out
