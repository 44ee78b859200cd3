"""The data of an identification: a :class:`~pinarm.SimulationResult` or a table, read, checked
and preprocessed (zero-phase low-pass, differentiation, trimming, decimation).

A table has the columns ``pinarm simulate --csv/--parquet`` writes (:mod:`pinarm.simulation.columns`):
``t [s]``, and per joint ``q_JOINT [rad]`` and ``tau_JOINT [N·m]`` (``[m]`` and ``[N]`` for a
prismatic joint), optionally ``v_JOINT`` and ``a_JOINT``; the unit in brackets may be left out,
other columns are ignored. From a :class:`~pinarm.SimulationResult` run with a ``sensor``, the
measured positions (``q_measured``, shifted back by the sensor's delay) and the applied torque
``tau`` are used, as on a real arm, and the velocity and acceleration are derived; without a
sensor, the exact q, q̇, q̈ of the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError, MissingDependencyError
from pinarm.simulation.columns import split_header
from pinarm.simulation.result import SimulationResult

MIN_SAMPLES = 20
"""The fewest samples a record may have (after trimming and decimation: more than the number of
base parameters per joint, see :func:`pinarm.identify`)."""

DEFAULT_CUTOFF = 10.0
"""The low-pass cutoff [Hz] when velocity and acceleration must be derived from positions."""

JITTER = 1e-3
"""The spread of the sample steps accepted as a fixed rate, relative to the mean step (a log's
time stamps jitter; the filter and the differences assume a fixed rate)."""

STILL = 1e-6
"""A joint whose position range stays below this [rad or m] never moves."""


@dataclass(frozen=True)
class Record:
    """The raw signals, shape (N, nv) each; ``v`` and ``a`` are ``None`` when absent."""

    t: np.ndarray
    q: np.ndarray
    tau: np.ndarray
    v: np.ndarray | None
    a: np.ndarray | None
    source: str


@dataclass(frozen=True)
class Samples:
    """The samples the regression uses, shape (N, nv) each, and what was done to get them."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    steps: tuple[str, ...]
    coulomb: np.ndarray | None = None


def read(data: Any, arm: Arm) -> Record:
    """``data`` (a SimulationResult, a DataFrame, or a CSV/Parquet path) as a checked
    :class:`Record`."""
    if isinstance(data, SimulationResult):
        rec = _from_result(data)
    elif isinstance(data, (str, Path)):
        rec = _from_table(_read_file(Path(data)), arm, str(data))
    elif type(data).__name__ == "DataFrame":
        rec = _from_table(data, arm, "the DataFrame")
    else:
        raise ConfigurationError(
            f"data: expected a SimulationResult, a pandas DataFrame or a CSV/Parquet path, "
            f"got {type(data).__name__}"
        )
    _check(rec, arm)
    return rec


def _from_result(result: SimulationResult) -> Record:
    t, tau = np.asarray(result.t, float), np.asarray(result.tau, float)
    if result.q_measured is None:
        a = np.asarray(result.a, float)
        return Record(t, np.asarray(result.q, float), tau, np.asarray(result.v, float), a,
                      "the run's exact q, q̇, q̈ (no sensor)")  # fmt: skip
    q = np.asarray(result.q_measured, float)
    shift = int(result.delay) * max(1, round(result.control_dt / result.dt)) if result.dt else 0
    source = "the sensor's q_measured (q̇, q̈ derived)"
    if shift:
        q, t, tau = q[shift:], t[:-shift], tau[:-shift]
        source += f", shifted back by its delay of {shift} samples"
    return Record(t, q, tau, None, None, source)


def _read_file(path: Path) -> Any:
    try:
        import pandas as pd
    except ImportError:
        raise MissingDependencyError(
            "identify", "pandas", "pip install 'pinarm[identify]'"
        ) from None
    if not path.is_file():
        raise ConfigurationError(f"data: {path} is not a file; give a CSV or Parquet file")
    suffix = path.suffix.lower()
    try:
        if suffix == ".parquet":
            try:
                import pyarrow  # noqa: F401
            except ImportError:
                raise MissingDependencyError(
                    "reading Parquet", "pyarrow", "pip install 'pinarm[parquet]'"
                ) from None
            return pd.read_parquet(path)
        if suffix in (".csv", ".txt"):
            return pd.read_csv(path)
    except (ValueError, OSError) as err:
        raise ConfigurationError(f"data: cannot read {path}: {err}") from None
    raise ConfigurationError(f"data: {path} is neither .csv nor .parquet; give one of those")


def _from_table(table: Any, arm: Arm, where: str) -> Record:
    by_key: dict[str, tuple[str, str | None]] = {}
    for header in table.columns:
        key, unit = split_header(str(header))
        by_key.setdefault(key, (str(header), unit))
    joints = arm.joint_names
    units = {"q": arm.position_units, "v": arm.velocity_units, "a": arm.acceleration_units,
             "tau": arm.effort_units}  # fmt: skip
    time_key = "t" if "t" in by_key else None
    missing = [] if time_key else ["t [s]"]
    for kind in ("q", "tau"):
        missing += [f"{kind}_{j} [{units[kind][i]}]" for i, j in enumerate(joints)
                    if f"{kind}_{j}" not in by_key]  # fmt: skip
    if missing:
        others = sorted(k[2:] for k in by_key if k.startswith("q_") and not k.startswith("q_ref"))
        if others and len(others) != arm.nv:
            raise ConfigurationError(
                f"data: {where} has positions of {len(others)} joints ({', '.join(others[:4])}"
                f"{', …' if len(others) > 4 else ''}), the arm {arm.name!r} has {arm.nv}; give a "
                f"run of this arm"
            )
        named = f" (it has q_{', q_'.join(others[:3])}: the names differ)" if others else ""
        raise ConfigurationError(
            f"data: {where} lacks the column{'s' * (len(missing) > 1)} {', '.join(missing[:3])}"
            f"{' …' if len(missing) > 3 else ''}{named}; name them as `pinarm simulate --csv` does"
        )

    def signal(name: str, required: bool) -> np.ndarray | None:
        if not all(f"{name}_{j}" in by_key for j in joints):
            if required:
                raise AssertionError(name)  # checked above
            return None
        cols = []
        for i, j in enumerate(joints):
            header, unit = by_key[f"{name}_{j}"]
            expected = units[name][i]
            if unit is not None and unit.replace("*", "·") != expected:
                raise ConfigurationError(
                    f"data: column {header!r} is in {unit}, the arm's joint {j!r} is in "
                    f"{expected}; convert it to {expected}"
                )
            cols.append(_numbers(table[header], header))
        return np.column_stack(cols)

    t_header, t_unit = by_key["t"]
    if t_unit not in (None, "s"):
        raise ConfigurationError(f"data: column {t_header!r} is in {t_unit}; give time in s")
    t = _numbers(table[t_header], t_header)
    q, tau = signal("q", True), signal("tau", True)
    assert q is not None and tau is not None
    return Record(t, q, tau, signal("v", False), signal("a", False), f"the columns of {where}")


def _numbers(column: Any, header: str) -> np.ndarray:
    try:
        return np.asarray(column, dtype=float)
    except (TypeError, ValueError):
        raise ConfigurationError(
            f"data: column {header!r} holds values that are not numbers; give numbers only"
        ) from None


def _check(rec: Record, arm: Arm) -> None:
    n = rec.t.shape[0]
    for name, x in (("q", rec.q), ("tau", rec.tau), ("v", rec.v), ("a", rec.a)):
        if x is not None and x.shape != (n, arm.nv):
            raise ConfigurationError(
                f"data: {name} has shape {x.shape}, expected ({n}, {arm.nv}) for the arm "
                f"{arm.name!r} ({arm.nv} joints)"
            )
    if n < MIN_SAMPLES:
        raise ConfigurationError(
            f"data: too few samples ({n}); identification needs at least {MIN_SAMPLES}, and "
            f"many more than the parameters (record a longer run)"
        )
    for name, x in (("t", rec.t), ("q", rec.q), ("tau", rec.tau), ("v", rec.v), ("a", rec.a)):
        if x is not None and not np.isfinite(x).all():
            row = int(np.flatnonzero(~np.isfinite(x.reshape(n, -1)).all(axis=1))[0])
            raise ConfigurationError(
                f"data: {name} is NaN or infinite at sample {row} (t = {rec.t[row]:g} s); "
                f"remove or fill those samples"
            )
    dt = np.diff(rec.t)
    if (dt <= 0).any():
        raise ConfigurationError("data: t must increase from sample to sample")
    mean = float(np.mean(dt))
    if np.ptp(dt) > JITTER * mean:
        raise ConfigurationError(
            f"data: the samples are not evenly spaced in time (steps from {dt.min():g} s to "
            f"{dt.max():g} s); resample them to a fixed rate"
        )


def still_joints(rec: Record, arm: Arm) -> list[str]:
    """The joints that never move in ``rec``."""
    span = np.ptp(rec.q, axis=0)
    return [arm.joint_names[i] for i in np.flatnonzero(span < STILL)]


def prepare(
    rec: Record, cutoff: float | None, trim: float | None, decimate: int | None, v_s: float
) -> Samples:
    """Filter, differentiate, trim and decimate ``rec`` (see :func:`pinarm.identify`)."""
    dt = float(rec.t[1] - rec.t[0])
    fs = 1.0 / dt
    steps = [f"data: {rec.source}, {rec.t.shape[0]} samples at {fs:g} Hz"]
    derive = rec.v is None or rec.a is None
    if cutoff is None and derive:
        cutoff = DEFAULT_CUTOFF
    q, tau = rec.q, rec.tau
    if cutoff is not None:
        cutoff = float(cutoff)
        if not (np.isfinite(cutoff) and 0 < cutoff < fs / 2):
            raise ConfigurationError(
                f"cutoff: expected a frequency in (0, {fs / 2:g}) Hz (below Nyquist), got {cutoff}"
            )
        from scipy.signal import butter, sosfiltfilt

        sos = butter(4, cutoff, fs=fs, output="sos")
        if rec.t.shape[0] <= 3 * 2 * sos.shape[0] + 1:
            raise ConfigurationError(f"data: too few samples ({rec.t.shape[0]}) to filter them")
        q, tau = sosfiltfilt(sos, q, axis=0), sosfiltfilt(sos, tau, axis=0)
        steps.append(f"zero-phase 4th-order Butterworth low-pass at {cutoff:g} Hz on q and τ")
    if derive:
        v = np.gradient(q, dt, axis=0)
        a = np.gradient(v, dt, axis=0)
        steps.append("q̇, q̈ by central differences of the filtered q")
    else:
        assert rec.v is not None and rec.a is not None
        v, a = rec.v, rec.a
        if cutoff is not None:
            v, a = sosfiltfilt(sos, v, axis=0), sosfiltfilt(sos, a, axis=0)
    coulomb = None
    if cutoff is not None:  # parallel filtering: the Coulomb column's step is smoothed like τ's
        coulomb = sosfiltfilt(sos, np.tanh(v / v_s), axis=0)
        steps.append(f"the Coulomb column tanh(q̇ / {v_s:g}) low-passed like τ (parallel filtering)")
    if trim is None:
        trim = 0.0 if cutoff is None else 2.0 / cutoff
    k = round(float(trim) / dt) if trim else 0
    if k:
        q, v, a, tau, t = q[k:-k], v[k:-k], a[k:-k], tau[k:-k], rec.t[k:-k]
        coulomb = None if coulomb is None else coulomb[k:-k]
        steps.append(f"trimmed {k * dt:g} s at each end (filter edges)")
    else:
        t = rec.t
    if decimate is None:
        decimate = max(1, int(fs / (10 * cutoff))) if cutoff is not None else 1
    if int(decimate) < 1:
        raise ConfigurationError(f"decimate: expected a whole number >= 1, got {decimate}")
    if decimate > 1:
        q, v, a, tau, t = (x[:: int(decimate)] for x in (q, v, a, tau, t))
        coulomb = None if coulomb is None else coulomb[:: int(decimate)]
        steps.append(f"every {int(decimate)}th sample kept ({fs / int(decimate):g} Hz)")
    if t.shape[0] < MIN_SAMPLES:
        raise ConfigurationError(
            f"data: too few samples left after trimming and decimation ({t.shape[0]}); record "
            f"a longer run or pass a smaller trim or decimate"
        )
    return Samples(t, q, v, a, tau, tuple(steps), coulomb)
