"""A controller's gains, declared once: :class:`GainSpec` and the checks that read it.

Each controller class lists its gains in ``GAINS``, a tuple of :class:`GainSpec` (name, shape,
bounds, unit, label). The constructors check their arguments with it, :meth:`Controller.bind`
builds the per-rollout gains ``row_gains`` from it, and the factory, the CLI's gain flags, the
sweep spaces and the gain search read it: no other place lists gain names.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pinarm._validate import joint_array
from pinarm.errors import ConfigurationError, ShapeError


@dataclass(frozen=True)
class GainSpec:
    """One gain of a controller.

    Attributes:
        name: the constructor's keyword, the attribute holding the nominal value and the key of
            ``gains=`` (``"kp"``).
        per_joint: one value per joint (a scalar is broadcast to every joint); ``False`` for a
            single number.
        low: the smallest allowed value (inclusive unless ``positive`` and ``low == 0``).
        high: the largest allowed value (inclusive).
        positive: the value must be > ``low`` (e.g. Λ > 0), not ≥.
        unit: the unit, as written in tables and help texts (``"N·m/rad"``).
        label: a short description for help texts and tables (``"proportional gain"``).
        width: a fixed size instead of the number of joints (3 for a gain per task axis x, y, z).
    """

    name: str
    per_joint: bool
    low: float = 0.0
    high: float = math.inf
    positive: bool = False
    unit: str = ""
    label: str = ""
    width: int | None = None

    def size(self, nv: int) -> int:
        """The number of values of this gain on an arm with ``nv`` joints."""
        if self.width is not None:
            return self.width
        return nv if self.per_joint else 1

    @property
    def bound(self) -> str:
        """The bound as text: ``">= 0"``, ``"> 0"`` or ``"in [1, 10]"``."""
        if math.isinf(self.high):
            return f"{'>' if self.positive else '>='} {self.low:g}"
        left = "(" if self.positive else "["
        return f"in {left}{self.low:g}, {self.high:g}]"

    def outside(self, arr: np.ndarray) -> np.ndarray:
        """A boolean mask of the entries outside the bounds (or not finite)."""
        above = arr > self.low if self.positive else arr >= self.low
        with np.errstate(invalid="ignore"):
            return ~(above & (arr <= self.high) & np.isfinite(arr))

    def parse(self, value: npt.ArrayLike, name: str | None = None) -> np.ndarray:
        """A constructor's argument as a float array of ndim 0 (scalar) or 1, checked.

        Raises:
            ConfigurationError: not numbers, not finite, or out of bounds.
            ShapeError: more than one dimension.
        """
        name = name or self.name
        arr = joint_array(value, name, expected="one number per joint")
        if self.outside(arr).any():
            raise ConfigurationError(
                f"{name}: every entry must be {self.bound}, got {arr.tolist()}"
            )
        return arr

    def nominal(self, value: npt.ArrayLike, nv: int, name: str | None = None) -> np.ndarray:
        """A constructor's argument checked and broadcast to shape (size,)."""
        arr = self.parse(value, name)
        n = self.size(nv)
        if arr.ndim == 1 and arr.shape[0] != n:
            raise ShapeError(name or self.name, (n,), arr.shape)
        return np.broadcast_to(arr, (n,)).copy()


def find(specs: Sequence[GainSpec], name: str) -> GainSpec:
    """The spec called ``name``."""
    return next(spec for spec in specs if spec.name == name)


def check_names(owner: str, specs: Sequence[GainSpec], names: object, what: str) -> None:
    """Refuse gain names that ``specs`` does not declare, in one line naming ``what``.

    Raises:
        ConfigurationError: an unknown name (the message lists the known ones).
    """
    known = [spec.name for spec in specs]
    unknown = sorted(str(n) for n in names if n not in known)  # type: ignore[attr-defined]
    if unknown:
        raise ConfigurationError(
            f"{what}: {owner} has no gain {', '.join(map(repr, unknown))}; its gains are: "
            f"{', '.join(known) if known else 'none'}"
        )


def row_gains(
    owner: str,
    specs: Sequence[GainSpec],
    nominal: Mapping[str, np.ndarray],
    gains: Mapping[str, npt.ArrayLike] | None,
    rows: int,
    nv: int,
) -> dict[str, np.ndarray]:
    """The gains of ``rows`` rollouts, shape (rows, size) each: ``gains[name]`` where given (one
    value per rollout, shape (rows,), or one per rollout and joint, (rows, size)), else the
    nominal value on every row.

    Raises:
        ConfigurationError: an unknown name, an entry out of bounds (naming the rollout).
        ShapeError: a value of another shape (a list of the wrong length).
    """
    given = dict(gains or {})
    check_names(owner, specs, given, "gains")
    out = {}
    for spec in specs:
        n = spec.size(nv)
        if spec.name not in given:
            out[spec.name] = np.broadcast_to(nominal[spec.name], (rows, n))
            continue
        key = f"gains[{spec.name!r}]"
        try:
            arr = np.array(given[spec.name], dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ConfigurationError(
                f"{key}: expected numbers, one per rollout ({rows}) or per rollout and joint "
                f"({rows}, {n})"
            ) from err
        if arr.shape == (rows,):
            arr = arr[:, None]
        if arr.shape not in ((rows, n), (rows, 1)):
            wrong = ShapeError(key, (rows, n), np.shape(given[spec.name]))
            wrong.args = (
                f"{key}: expected one value per rollout, shape ({rows},), or one per rollout and "
                f"{'joint' if spec.width is None else 'axis'}, ({rows}, {n}); got shape "
                f"{np.shape(given[spec.name])}",
            )
            raise wrong
        bad = spec.outside(arr)
        if bad.any():
            row = int(np.argwhere(bad)[0, 0])
            raise ConfigurationError(
                f"{key}: every entry must be finite and {spec.bound}; rollout {row} has "
                f"{np.atleast_1d(arr[row]).tolist()}"
            )
        out[spec.name] = np.broadcast_to(arr, (rows, n))
    return out
