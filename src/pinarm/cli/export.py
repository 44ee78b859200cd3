"""``pinarm simulate --csv PATH / --parquet PATH``: a run's time series, one column per signal and
joint, with its unit in the column's name (``q_joint1 [rad]``).

Columns, in order: ``t [s]``; per joint ``q``, ``v``, ``tau`` (after the torque limit), the
references ``q_ref``, ``v_ref``, ``a_ref``, the error ``e = q − q_ref`` and, for a controller with
one, the sliding variable ``s``. Prismatic joints are in m, m/s and N. For an arm with continuous
joints (whose configuration is cos θ, sin θ) ``q`` is the angle q_ref + e. CSV needs nothing
beyond numpy; Parquet needs pyarrow (``pip install 'pinarm[parquet]'``).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pinarm.errors import ConfigurationError, MissingDependencyError
from pinarm.simulation.columns import TIME, column

if TYPE_CHECKING:
    from pinarm.arm import Arm
    from pinarm.simulation.result import SimulationResult

PARQUET_INSTALL = "pip install 'pinarm[parquet]'"


def _units(arm: Arm, nv: int) -> dict[str, tuple[str, ...]]:
    """Each joint's unit per kind of signal, from the arm (:attr:`pinarm.Arm.position_units`
    and friends, the one owner); radians when the arm does not match the run."""
    kinds = {"position": "rad", "velocity": "rad/s", "acceleration": "rad/s²", "effort": "N·m"}
    out = {}
    for kind, default in kinds.items():
        units = tuple(getattr(arm, f"{kind}_units", ()))
        out[kind] = units if len(units) == nv else (default,) * nv
    return out


def time_series(result: SimulationResult, arm: Arm) -> dict[str, np.ndarray]:
    """The run's signals as named columns (name with unit → values, shape (N,)), in order."""
    nv = result.e.shape[1]
    names = list(result.joint_names) or [f"joint{j + 1}" for j in range(nv)]
    units = _units(arm, nv)
    q = result.q if result.q.shape[1] == nv else result.q_ref + result.e
    signals: list[tuple[str, np.ndarray, str]] = [
        ("q", q, "position"),
        ("v", result.v, "velocity"),
        ("tau", result.tau, "effort"),
        ("q_ref", result.q_ref, "position"),
        ("v_ref", result.v_ref, "velocity"),
        ("a_ref", result.a_ref, "acceleration"),
        ("e", result.e, "position"),
    ]
    if result.s is not None:
        signals.append(("s", result.s, "velocity"))
    columns: dict[str, np.ndarray] = {TIME: np.asarray(result.t, dtype=float)}
    for signal, values, kind in signals:
        for j, name in enumerate(names):
            columns[column(signal, name, units[kind][j])] = np.asarray(values[:, j], dtype=float)
    return columns


def _target(path: Path, flag: str) -> Path:
    if path.is_dir():
        raise ConfigurationError(f"{flag}: {path} is a folder; give a file name")
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def write_csv(result: SimulationResult, arm: Arm, path: Path) -> Path:
    """Write :func:`time_series` as CSV (UTF-8, a header row of names with units)."""
    columns = time_series(result, arm)
    out = _target(Path(path), "--csv")
    data = np.column_stack(list(columns.values()))
    np.savetxt(
        out,
        data,
        fmt="%.10g",
        delimiter=",",
        header=",".join(columns),
        comments="",
        encoding="utf-8",
    )
    return out


def check_parquet() -> None:
    """Raise :class:`MissingDependencyError` unless pyarrow can be imported."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise MissingDependencyError("--parquet", "pyarrow", PARQUET_INSTALL) from None


def write_parquet(result: SimulationResult, arm: Arm, path: Path) -> Path:
    """Write :func:`time_series` as a Parquet file (one float64 column per name)."""
    check_parquet()
    import pyarrow as pa
    import pyarrow.parquet as pq

    out = _target(Path(path), "--parquet")
    table = pa.table(time_series(result, arm))
    pq.write_table(table, out)
    return out
