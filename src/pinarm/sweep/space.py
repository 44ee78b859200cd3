r"""A sweep's parameter space: grids, and distributions drawn at random or by Latin hypercube.

A :class:`Space` maps parameter names to dimensions. :class:`Grid` dimensions are crossed (their
Cartesian product); the distributions (:class:`Uniform`, :class:`LogUniform`, :class:`Normal`)
are drawn ``n`` times with a seed, by plain random sampling or by Latin hypercube (one sample in
each of ``n`` equal-probability strata per dimension), and every grid point gets the same ``n``
draws (common random numbers, so that grid points are compared on the same uncertainty). The
rollouts are the grid points × the draws, grid-major.

Parameter names (``[j]`` is a joint index from 0; without it the value is used for every joint):

- ``payload`` [kg]: a point mass at the end-effector frame of the plant;
- ``mass_scale`` or ``mass_scale[j]`` [-]: the plant's link masses and inertias times this factor;
- ``q0[j]`` [rad], ``v0[j]`` [rad/s]: the initial state (other joints keep the nominal one);
- a gain the controller's class declares in its ``GAINS`` (e.g. ``kp`` of the
  :class:`~pinarm.PID`, ``k2`` of the :class:`~pinarm.SuperTwistingSMC`), or that gain of joint
  j, ``kp[j]``.

>>> from pinarm.sweep import Grid, Space, Uniform
>>> space = Space({"kp": Grid([10.0, 20.0]), "payload": Uniform(0.0, 3.0)}, n=3, seed=0)
>>> columns = space.expand()
>>> columns["kp"].tolist(), columns["payload"].round(2).tolist()
([10.0, 10.0, 10.0, 20.0, 20.0, 20.0], [1.91, 0.81, 0.12, 1.91, 0.81, 0.12])
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy.special import ndtri

from pinarm.errors import ConfigurationError

METHODS = ("random", "lhs")
"""How the distributions are drawn: independent random samples, or a Latin hypercube."""

PLANT_PARAMETERS = ("payload", "mass_scale")
"""The parameters that change the plant (each distinct value pair is its own arm)."""

STATE_PARAMETERS = ("q0", "v0")
"""The parameters of the initial state (per joint: ``q0[j]``, ``v0[j]``)."""

_NAME = re.compile(r"^([a-z_][a-z0-9_]*)(?:\[(\d+)\])?$")


def split_name(name: str) -> tuple[str, int | None]:
    """``"kp[1]"`` → ``("kp", 1)``; ``"payload"`` → ``("payload", None)``."""
    match = _NAME.match(name)
    if match is None:
        raise ConfigurationError(
            f"space: {name!r} is not a parameter name; write e.g. 'payload', 'kp' or 'kp[0]'"
        )
    base, joint = match.groups()
    return base, None if joint is None else int(joint)


def _quantised(x: np.ndarray, step: float | None) -> np.ndarray:
    return x if step is None else np.round(x / step) * step


def _finite(name: str, **values: float | None) -> None:
    for key, v in values.items():
        if v is not None and not math.isfinite(v):
            raise ConfigurationError(f"{name}: {key} must be a finite number, got {v!r}")


@dataclass(frozen=True)
class Grid:
    """Fixed values, crossed with the other grids.

    Args:
        values: the values, at least one, finite.
    """

    values: tuple[float, ...]

    def __init__(self, values: npt.ArrayLike) -> None:
        arr = np.atleast_1d(np.asarray(values, dtype=float))
        if arr.ndim != 1 or arr.size == 0:
            raise ConfigurationError(f"Grid: needs at least one value, got {values!r}")
        if not np.isfinite(arr).all():
            raise ConfigurationError(f"Grid: every value must be finite, got {arr.tolist()}")
        object.__setattr__(self, "values", tuple(arr.tolist()))

    @classmethod
    def linspace(cls, low: float, high: float, num: int) -> Grid:
        """``num`` evenly spaced values from ``low`` to ``high`` (both included)."""
        _check_range("Grid.linspace", low, high)
        if int(num) < 1:
            raise ConfigurationError(f"Grid.linspace: num must be >= 1, got {num!r}")
        return cls(np.linspace(low, high, int(num)))

    @classmethod
    def logspace(cls, low: float, high: float, num: int) -> Grid:
        """``num`` values from ``low`` to ``high``, evenly spaced on a log scale (``low`` > 0)."""
        _check_range("Grid.logspace", low, high, positive=True)
        if int(num) < 1:
            raise ConfigurationError(f"Grid.logspace: num must be >= 1, got {num!r}")
        return cls(np.geomspace(low, high, int(num)))


def _check_range(name: str, low: float, high: float, *, positive: bool = False) -> None:
    _finite(name, low=low, high=high)
    if not low < high:
        raise ConfigurationError(
            f"{name}: the range [{low!r}, {high!r}] is empty or inverted; need low < high"
        )
    if positive and low <= 0:
        raise ConfigurationError(f"{name}: needs low > 0 for a log scale, got {low!r}")


@dataclass(frozen=True)
class Uniform:
    """Uniform on [low, high], optionally rounded to multiples of ``step`` (fewer distinct plants).

    Args:
        low, high: the range, low < high.
        step: round every draw to a multiple of it (> 0), or ``None``.
    """

    low: float
    high: float
    step: float | None = None

    def __post_init__(self) -> None:
        _check_range("Uniform", self.low, self.high)
        _check_step("Uniform", self.step)

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The value at probability ``u`` in (0, 1)."""
        return _quantised(self.low + u * (self.high - self.low), self.step)


@dataclass(frozen=True)
class LogUniform:
    """Log-uniform on [low, high], 0 < low < high (for gains spanning decades)."""

    low: float
    high: float

    def __post_init__(self) -> None:
        _check_range("LogUniform", self.low, self.high, positive=True)

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The value at probability ``u`` in (0, 1)."""
        return np.asarray(np.exp(np.log(self.low) + u * np.log(self.high / self.low)))


@dataclass(frozen=True)
class Normal:
    """Normal with ``mean`` and ``std`` > 0, optionally rounded to multiples of ``step``."""

    mean: float
    std: float
    step: float | None = None

    def __post_init__(self) -> None:
        _finite("Normal", mean=self.mean, std=self.std)
        if not self.std > 0:
            raise ConfigurationError(f"Normal: std must be > 0, got {self.std!r}")
        _check_step("Normal", self.step)

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The value at probability ``u`` in (0, 1)."""
        return _quantised(self.mean + self.std * ndtri(u), self.step)


def _check_step(name: str, step: float | None) -> None:
    if step is not None and not (math.isfinite(step) and step > 0):
        raise ConfigurationError(f"{name}: step must be a number > 0, got {step!r}")


Distribution = Uniform | LogUniform | Normal
Dimension = Grid | Distribution


@dataclass(frozen=True)
class Space:
    """The parameters a sweep varies, and how (see the module docstring for names and layout).

    Args:
        params: parameter name → :class:`Grid` or a distribution.
        n: draws of the distributions (required if there is one; ignored otherwise).
        method: ``"random"`` or ``"lhs"`` (Latin hypercube).
        seed: the random generator's seed; required when there are distributions and
            ``reproducible`` is true.
        reproducible: refuse to draw without a seed (default); ``False`` draws fresh samples.
    """

    params: Mapping[str, Dimension]
    n: int | None = None
    method: str = "random"
    seed: int | None = None
    reproducible: bool = True
    names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        if not self.params:
            raise ConfigurationError("space: no parameter given; name at least one")
        for name, dim in self.params.items():
            split_name(name)
            if not isinstance(dim, (Grid, Uniform, LogUniform, Normal)):
                raise ConfigurationError(
                    f"space: {name!r} must be a Grid, Uniform, LogUniform or Normal, "
                    f"got {type(dim).__name__}"
                )
        if self.method not in METHODS:
            raise ConfigurationError(
                f"space: method must be one of {', '.join(METHODS)}, got {self.method!r}"
            )
        if self.random and (self.n is None or int(self.n) < 1):
            raise ConfigurationError(
                f"space: n (the number of draws of the distributions) must be >= 1, got {self.n!r}"
            )
        object.__setattr__(self, "names", tuple(self.params))

    @property
    def random(self) -> bool:
        """Whether any dimension is a distribution."""
        return any(not isinstance(d, Grid) for d in self.params.values())

    @property
    def size(self) -> int:
        """The number of rollouts: grid points × draws."""
        grid = math.prod(len(d.values) for d in self.params.values() if isinstance(d, Grid))
        return grid * (int(self.n or 1) if self.random else 1)

    def expand(self, seed: int | None = None) -> dict[str, np.ndarray]:
        """Every rollout's parameter values, one array of :attr:`size` per name.

        Args:
            seed: overrides :attr:`seed` (e.g. ``sweep(..., seed=)``).

        Raises:
            ConfigurationError: there are distributions, ``reproducible`` is true and no seed.
        """
        seed = self.seed if seed is None else seed
        grids = {k: d.values for k, d in self.params.items() if isinstance(d, Grid)}
        dists = {k: d for k, d in self.params.items() if not isinstance(d, Grid)}
        points = list(itertools.product(*grids.values())) or [()]
        draws = 1
        sampled: dict[str, np.ndarray] = {}
        if dists:
            if seed is None and self.reproducible:
                raise ConfigurationError(
                    "space: the distributions need a seed to be reproducible; give seed=0 (or "
                    "any integer), or reproducible=False to draw fresh samples"
                )
            draws = int(self.n or 1)
            u = _unit_samples(np.random.default_rng(seed), draws, len(dists), self.method)
            sampled = {k: d.ppf(u[:, i]) for i, (k, d) in enumerate(dists.items())}
        out: dict[str, np.ndarray] = {}
        grid_cols = np.array(points, dtype=float).reshape(len(points), len(grids))
        for i, name in enumerate(grids):
            out[name] = np.repeat(grid_cols[:, i], draws)
        for name, values in sampled.items():
            out[name] = np.tile(values, len(points))
        return {name: out[name] for name in self.params}


def _unit_samples(rng: np.random.Generator, n: int, d: int, method: str) -> np.ndarray:
    """(n, d) probabilities in (0, 1): independent uniforms, or a Latin hypercube."""
    if method == "random":
        u = rng.random((n, d))
    else:
        strata = np.column_stack([rng.permutation(n) for _ in range(d)]).reshape(n, d)
        u = (strata + rng.random((n, d))) / n
    return np.clip(u, 1e-12, 1.0 - 1e-12)


def dimension_from_dict(name: str, spec: Mapping[str, object] | Sequence[float]) -> Dimension:
    """A dimension from a TOML value: a list (a grid), or a table with one kind key.

    ``[1, 2, 3]``, ``{grid = [..]}``, ``{linspace = [low, high, num]}``,
    ``{logspace = [low, high, num]}``, ``{uniform = [low, high], step = 0.1}``,
    ``{loguniform = [low, high]}``, ``{normal = [mean, std], step = ...}``.
    """
    if not isinstance(spec, Mapping):
        return Grid(np.asarray(spec, dtype=float))
    kinds = ("grid", "linspace", "logspace", "uniform", "loguniform", "normal")
    given = [k for k in spec if k in kinds]
    extra = [k for k in spec if k not in (*kinds, "step")]
    if len(given) != 1 or extra:
        raise ConfigurationError(
            f"space: {name!r} needs exactly one of {', '.join(kinds)} (and optionally step), "
            f"got {sorted(spec)}"
        )
    kind = given[0]
    args = spec[kind]
    if not isinstance(args, Sequence) or isinstance(args, str):
        raise ConfigurationError(f"space: {name!r}: {kind} takes a list of numbers, got {args!r}")
    values = [float(a) for a in args]
    step = spec.get("step")
    step_value = None if step is None else float(step)  # type: ignore[arg-type]
    need = {"linspace": 3, "logspace": 3, "uniform": 2, "loguniform": 2, "normal": 2}
    if kind in need and len(values) != need[kind]:
        raise ConfigurationError(
            f"space: {name!r}: {kind} takes {need[kind]} numbers, got {len(values)}"
        )
    if kind == "grid":
        return Grid(values)
    if kind in ("linspace", "logspace"):
        make = Grid.linspace if kind == "linspace" else Grid.logspace
        return make(values[0], values[1], int(values[2]))
    if kind == "uniform":
        return Uniform(values[0], values[1], step_value)
    if kind == "loguniform":
        return LogUniform(values[0], values[1])
    return Normal(values[0], values[1], step_value)
