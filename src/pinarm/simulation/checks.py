"""The input checks of :func:`pinarm.simulate`: times, step count, start state, limits, probes."""

from __future__ import annotations

import linecache
import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from pinarm._validate import positive_time, vector
from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.function import FunctionController
from pinarm.errors import ConfigurationError, ShapeError
from pinarm.references.base import Reference, RefSample
from pinarm.references.function import FunctionReference
from pinarm.simulation.plant.seam import VELOCITY_BOUND

MAX_SAMPLES = 50_000_000
"""The most samples a run may record (⌊duration / dt⌋ + 1); more is refused before allocating."""

MAX_RUN_BYTES = 4 * 2**30
"""The most memory [bytes] a run's arrays may take; more is refused before allocating."""

MAX_ROLLOUTS = 1_000_000
"""The most rollouts one :func:`pinarm.simulate_batch` call may run (each holds its state, its
controller's and its reference's); a sweep runs more in chunks."""

Disturbance = Callable[[float], npt.ArrayLike]


def float_array(value: object, name: str) -> np.ndarray:
    """``value`` as a float array, or a :class:`ConfigurationError` naming ``name`` (text,
    ``None`` entries or ragged rows instead of numbers)."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise ConfigurationError(
            f"{name}: expected numbers (one row per rollout), got {_preview(value)}"
        ) from None


def rollout_count(rows: int) -> int:
    """``rows`` checked against :data:`MAX_ROLLOUTS`."""
    if rows > MAX_ROLLOUTS:
        raise ConfigurationError(
            f"q0: {rows} rollouts in one batch are more than {MAX_ROLLOUTS} "
            "(pinarm.simulation.checks.MAX_ROLLOUTS); run them in chunks (pinarm.sweep does)"
        )
    return rows


def _preview(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:60] + f"… ({len(text)} characters)"


def as_controller(controller: object) -> Controller:
    """A Controller as it is; any other callable wrapped in a FunctionController."""
    if isinstance(controller, Controller):
        return controller
    if not callable(controller):
        raise ConfigurationError(
            f"controller: expected a pinarm Controller (PID, SlidingMode, ...) or a function "
            f"(t, q, v, ref) -> tau, got {type(controller).__name__}"
        )
    return FunctionController(controller)


def as_reference(reference: object, nv: int) -> Reference:
    """A Reference of size nv; any other callable wrapped in a FunctionReference."""
    if not isinstance(reference, Reference):
        if not callable(reference):
            raise ConfigurationError(
                f"reference: expected a pinarm Reference (Step, Sinusoid, ...) or a function "
                f"t -> (q_d, qd_d, qdd_d), got {type(reference).__name__}"
            )
        reference = FunctionReference(reference, nv)
    if reference.n != nv:
        raise ShapeError("reference (its n, one entry per joint)", (nv,), (reference.n,))
    return reference


def sampler(reference: Reference) -> Callable[[float], RefSample]:
    """``reference`` itself if it returns :class:`RefSample`, else a function that converts its
    plain ``(q_d, qd_d, qdd_d)`` tuples (a :class:`Reference` written before RefSample)."""
    if isinstance(reference(0.0), RefSample):
        return reference
    return lambda t: RefSample._make(reference(t))


def step_count(arm: Arm, duration: float, dt: float) -> int:
    """⌊duration / dt⌋ (within 1e-9 steps), at least 1, and at most MAX_SAMPLES − 1."""
    ratio = duration / dt
    if ratio < 1.0 - 1e-9:
        raise ConfigurationError(
            f"duration: {duration:g} s is shorter than one step dt = {dt:g} s; give duration >= dt"
        )
    columns = 1 + arm.nq + 9 * arm.nv  # t, q, and (at most) nine (N, nv) arrays
    size = 8.0 * (ratio + 1.0) * columns  # inf when duration / dt overflows
    if ratio + 1.0 > MAX_SAMPLES or size > MAX_RUN_BYTES:
        raise ConfigurationError(
            f"duration / dt = {duration:g} s / {dt:g} s gives {ratio + 1.0:.3g} samples, more "
            f"than a run may record ({MAX_SAMPLES:.0e} samples, {format_bytes(MAX_RUN_BYTES)}): "
            f"they would take {format_bytes(size)} of memory; use a larger dt or a shorter duration"
        )
    return max(1, math.floor(ratio + 1e-9))


def format_bytes(size: float) -> str:
    """A byte count with a binary prefix, e.g. ``"6.94 EiB"``."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if size < 1024.0 or unit == "EiB":
            return f"{size:.3g} {unit}"
        size /= 1024.0
    raise AssertionError("unreachable")


def control_ratio(control_dt: float | None, dt: float) -> int:
    if control_dt is None:
        return 1
    cdt = positive_time(control_dt, "control_dt")
    ratio = cdt / dt
    if not ratio < 2.0**53:  # round() of it would overflow or lose the integer
        raise ConfigurationError(
            f"control_dt: {cdt:g} s is {ratio:.3g} steps dt = {dt:g} s; give a control period "
            "no longer than the run"
        )
    whole = round(ratio)
    if whole < 1 or abs(ratio - whole) > 1e-9 * max(ratio, 1.0):
        raise ConfigurationError(
            f"control_dt: must be a whole multiple of dt = {dt:g} s, got {cdt:g} s "
            f"(= {ratio:.6g} dt); choose dt that divides the control period"
        )
    return int(whole)


def initial_configuration(
    arm: Arm, reference: Reference | None, q0: npt.ArrayLike | None
) -> np.ndarray:
    if q0 is None:
        if reference is None:
            return arm.neutral()
        q = vector(reference.start, arm.nv, "reference.start")
    else:
        try:
            shape = np.shape(q0)
        except ValueError:  # ragged
            shape = ()
        q = vector(q0, shape[0] if len(shape) == 1 else arm.nq, "q0")
        if q.shape != (arm.nq,) and q.shape != (arm.nv,):
            raise ShapeError("q0", (arm.nq,), q.shape)
        if q.shape == (arm.nq,):
            return q.copy()
    return arm.configuration(q)


def start_velocity(nv: int, v0: npt.ArrayLike | None) -> np.ndarray:
    """The start velocity, shape (nv,): zeros by default, else finite and below the blow-up bound."""
    if v0 is None:
        return np.zeros(nv)
    v = vector(v0, nv, "v0").copy()
    if not (np.abs(v) < VELOCITY_BOUND).all():
        raise ConfigurationError(
            f"v0: every joint speed must be below {VELOCITY_BOUND:g} rad/s (the simulator stops "
            f"a run beyond it), got {v.tolist()}"
        )
    return v


def torque_limit_vector(arm: Arm, value: float | npt.ArrayLike | str | None) -> np.ndarray | None:
    if value is None:
        return None
    if isinstance(value, str):
        if value != "urdf":
            raise ConfigurationError(
                f"torque_limit: expected a number, one number per joint or 'urdf', got {value!r}"
            )
        limit = arm.effort_limit
        bad = [n for n, x in zip(arm.joint_names, limit, strict=False) if not x > 0]
        if bad:
            raise ConfigurationError(
                f"torque_limit='urdf': the URDF gives no positive effort limit for joint(s) "
                f"{', '.join(bad)}; pass the limits as numbers instead"
            )
        return limit
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError("torque_limit: expected numbers [N·m]") from err
    if arr.ndim == 0:
        arr = np.full(arm.nv, float(arr))
    if arr.shape != (arm.nv,):
        raise ShapeError("torque_limit", (arm.nv,), arr.shape)
    if np.isnan(arr).any() or (arr <= 0).any():
        raise ConfigurationError(
            f"torque_limit: every entry must be > 0 N·m (inf for none), got {arr.tolist()}"
        )
    if np.isinf(arr).all():
        return None  # no joint is limited
    return np.minimum(arr, NO_LIMIT)


NO_LIMIT = 1e300
"""[N·m] what ``torque_limit=inf`` becomes on a joint when others are limited: no finite torque
reaches it, and the controllers' arithmetic on it stays finite."""


def check_disturbance(disturbance: Disturbance, nv: int) -> None:
    if not callable(disturbance):
        raise ConfigurationError(
            f"disturbance: expected a function t -> tau_ext, got {type(disturbance).__name__}"
        )
    vector(disturbance(0.0), nv, "disturbance(0)")


def check_controller_output(
    controller: Controller, reference: Callable[[float], RefSample], q: np.ndarray, v: np.ndarray
) -> None:
    """One probe call of the fast path at the start state (the caller resets afterwards)."""
    controller.reset()
    with np.errstate(all="ignore"):  # a huge start makes a huge torque: the run reports it
        tau = controller.compute(0.0, q.copy(), v.copy(), reference(0.0))
    where = (
        f"torque returned by the controller function {controller.name!r}"
        if isinstance(controller, FunctionController)
        else f"torque returned by {type(controller).__name__}.compute()"
    )
    if np.shape(tau) != v.shape:
        raise ShapeError(where, v.shape, np.shape(tau))
    if not isinstance(tau, np.ndarray) or tau.dtype != np.float64:
        kind = type(tau).__name__
        kind += f" of {tau.dtype}" if isinstance(tau, np.ndarray) else ""
        raise ConfigurationError(
            f"{where}: must be a float64 numpy array of shape {v.shape}, got a {kind}; return "
            "np.asarray(tau, dtype=float), or pass a plain function (t, q, v, ref) -> tau "
            "instead, which may return any array-like"
        )


def check_rows_output(
    controller: Controller, samplers: Sequence[Callable[[float], RefSample]],
    ref_index: np.ndarray | None, q: np.ndarray, v: np.ndarray,
) -> None:  # fmt: skip
    """One probe call of a bound rows controller at the start states (B rows; the caller resets
    afterwards). A :class:`~pinarm.controllers.RowLoop` probes its first copy on one row, with
    the words of :func:`check_controller_output`."""
    from pinarm.controllers.row_loop import RowLoop

    if isinstance(controller, RowLoop):
        first = samplers[0 if ref_index is None else int(ref_index[0])]
        check_controller_output(controller.copies[0], first, q[0], v[0])
        return
    controller.reset()
    if ref_index is None:
        ref = samplers[0](0.0)
    else:
        samples = [r(0.0) for r in samplers]
        ref = RefSample(*(np.stack([x[j] for x in samples])[ref_index] for j in range(3)))
    with np.errstate(all="ignore"):  # a huge start makes a huge torque: the run reports it
        tau = controller.compute(0.0, q.copy(), v.copy(), ref)
    where = f"torque returned by {type(controller).__name__}.compute() on {len(q)} row(s)"
    if np.shape(tau) != v.shape:
        raise ShapeError(where, v.shape, np.shape(tau))
    if not isinstance(tau, np.ndarray) or tau.dtype != np.float64:
        raise ConfigurationError(
            f"{where}: must be a float64 numpy array of shape {v.shape}, got a "
            f"{type(tau).__name__}; return np.asarray(tau, dtype=float)"
        )


def bad_output(err: Exception, controller: Controller, nv: int) -> tuple[float, int, str] | None:
    """After a loop raised ``err``: which callable failed or returned a bad value, at what time.

    The outputs are checked once, at t = 0 (the probes above); this runs only on failure. It
    reads the loop's statement and last values (the reference's sample, the controller's torque,
    the disturbance) from the frame that raised and returns (t, the valid sample count, a
    message), or ``None`` when no callable is at fault (``err`` is then a bug to re-raise).
    """
    tb, frame, line = err.__traceback__, None, ""
    while tb is not None:
        if tb.tb_frame.f_code.co_name in ("run_fixed", "run_adaptive"):
            frame = tb.tb_frame.f_locals
            line = linecache.getline(tb.tb_frame.f_code.co_filename, tb.tb_lineno)
        tb = tb.tb_next
    if frame is None or "t" not in frame:
        return None
    t, i = float(frame["t"]), int(frame["i"])
    names = {
        "reference(": "the reference",
        "compute(": f"the controller {controller.name!r}",
        "dist(": "the disturbance",
    }
    for call, who in names.items():
        if call in line.replace("disturbance(", "dist("):
            return t, i, f"at t = {t:g} s {who} failed ({type(err).__name__}: {err!s:.100})"
    outputs: list[tuple[str, object, int]] = [("reference(", frame.get("ref"), 3)]
    outputs.append(("compute(", frame.get("u"), 1))
    if "ext" in frame:  # a disturbance was given and called
        outputs.append(("dist(", frame.get("ext"), 1))
    for call, value, rows in outputs:
        if problem := _output_problem(value, rows, nv):
            return t, i, f"at t = {t:g} s {names[call]} returned {problem}; the run stops there"
    return None


def _output_problem(value: object, rows: int, nv: int) -> str:
    """What is wrong with a callable's output (``""`` if nothing): ``rows`` vectors of size nv."""
    if value is None:
        return "None"
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return f"{type(value).__name__} {value!r:.40}, not numbers"
    want = (nv,) if rows == 1 else (rows, nv)
    if arr.shape != want:
        return f"shape {arr.shape}, expected {want}"
    return ""


def nonfinite_output(arrays: dict[str, np.ndarray | None], n: int) -> tuple[int, str] | None:
    """The first of ``n`` samples at which a recorded output (the reference's, the disturbance's)
    is NaN or infinite, and a message naming it; ``None`` if all are finite (one pass, cheap)."""
    first, who = n, ""
    for name, arr in arrays.items():
        if arr is not None:
            bad = ~np.isfinite(arr[:first]).all(axis=1)
            if bad.any():
                first, who = int(np.argmax(bad)), name
    return None if not who else (first, f"{who} became NaN or infinite; the run stops there")
