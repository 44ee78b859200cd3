"""``pinarm simulate --csv PATH / --parquet PATH``: a run's time series, one column per signal and
joint, with its unit in the column's name (``q_joint1 [rad]``).

Columns, in order: ``t [s]``; per joint ``q``, ``v``, ``tau`` (after the torque limit), the
references ``q_ref``, ``v_ref``, ``a_ref``, the error ``e = q − q_ref`` and, for a controller with
one, the sliding variable ``s``. Prismatic joints are in m, m/s and N. For an arm with continuous
joints (whose configuration is cos θ, sin θ) ``q`` is the angle q_ref + e. CSV needs nothing
beyond numpy; Parquet needs pyarrow (``pip install 'pinarm[parquet]'``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from pinarm.errors import ConfigurationError, MissingDependencyError

PARQUET_INSTALL = "pip install 'pinarm[parquet]'"


def _prismatic(arm: Any) -> list[bool]:
    """Per moving joint, whether it is prismatic (its coordinate a length [m])."""
    kinds = [joint.shortname() for joint in arm.model.joints[1:] if joint.nv > 0]
    return [bool(re.fullmatch(r"JointModel(P[XYZ]|PrismaticUnaligned)", k)) for k in kinds]


def time_series(result: Any, arm: Any) -> dict[str, np.ndarray]:
    """The run's signals as named columns (name with unit → values, shape (N,)), in order."""
    nv = result.e.shape[1]
    names = list(result.joint_names) or [f"joint{j + 1}" for j in range(nv)]
    linear = _prismatic(arm)
    if len(linear) != nv:
        linear = [False] * nv
    q = result.q if result.q.shape[1] == nv else result.q_ref + result.e
    signals: list[tuple[str, np.ndarray, tuple[str, str]]] = [
        ("q", q, ("rad", "m")),
        ("v", result.v, ("rad/s", "m/s")),
        ("tau", result.tau, ("N·m", "N")),
        ("q_ref", result.q_ref, ("rad", "m")),
        ("v_ref", result.v_ref, ("rad/s", "m/s")),
        ("a_ref", result.a_ref, ("rad/s²", "m/s²")),
        ("e", result.e, ("rad", "m")),
    ]
    if result.s is not None:
        signals.append(("s", result.s, ("rad/s", "m/s")))
    columns: dict[str, np.ndarray] = {"t [s]": np.asarray(result.t, dtype=float)}
    for signal, values, units in signals:
        for j, name in enumerate(names):
            columns[f"{signal}_{name} [{units[linear[j]]}]"] = np.asarray(values[:, j], dtype=float)
    return columns


def _target(path: Path, flag: str) -> Path:
    if path.is_dir():
        raise ConfigurationError(f"{flag}: {path} is a folder; give a file name")
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def write_csv(result: Any, arm: Any, path: Path) -> Path:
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


def write_parquet(result: Any, arm: Any, path: Path) -> Path:
    """Write :func:`time_series` as a Parquet file (one float64 column per name)."""
    check_parquet()
    import pyarrow as pa
    import pyarrow.parquet as pq

    out = _target(Path(path), "--parquet")
    table = pa.table(time_series(result, arm))
    pq.write_table(table, out)
    return out
