""":class:`CompiledStepper`: the plant stepped in C++ (the extension ``pinarm._stepper``).

The same :class:`~pinarm.simulation.plant.seam.Stepper` as
:class:`~pinarm.simulation.plant.numpy_stepper.NumpyStepper`, operation for operation: RK4 or
semi-implicit Euler with the torque held, ABA (convention WORLD) on each row's own model, the
mimic projection M(q)⁻¹ (τ − h) for a model with mimic joints, ``pinocchio::integrate`` when
nq ≠ nv, friction at every stage, the joint stops' clamp and velocity reset, the blow-up check.
Rows are independent over an interval (their torque is held), so the extension steps each row
through the whole interval on one thread; threads share the rows in contiguous blocks, with the
GIL released, and a row's numbers do not depend on the thread count.

Models cross once per run: the extension keeps a pointer to each ``pinocchio.Model`` that pin's
Python binding owns (boost.python's lvalue extraction: no copy and no serialization, which in
Pinocchio 4.1 cannot round-trip a model with mimic joints) and holds the Python objects alive;
it keeps one ``pinocchio::Data`` per thread and plant across calls.

Everything reaching the extension is checked here first (shapes, dtypes, index ranges, sizes of
the models); the extension repeats the checks that keep memory safe. Non-finite states and
torques are not errors at this level: as in the reference stepper, they end the row as a blow-up.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np
import pinocchio as pin

from pinarm.errors import ConfigurationError, ShapeError
from pinarm.simulation.plant.seam import VELOCITY_BOUND, Interval, PlantRows

_stepper: Any
try:  # built by the project's install (scikit-build-core); absent in a bare source checkout
    _stepper = importlib.import_module("pinarm._stepper")
except ImportError as err:  # pragma: no cover - exercised only without the build
    _stepper = None
    IMPORT_ERROR: str = str(err)
else:
    IMPORT_ERROR = ""

_BOUND2 = VELOCITY_BOUND * VELOCITY_BOUND
_NO_HITS = np.empty((0, 3), dtype=np.intp)
_NO_HIT_V = np.empty(0)
ROWS_PER_THREAD = 8
"""A call gives each thread at least this many rows (starting a thread costs tens of µs)."""
MAX_ROWS = 2**31 - 1
"""The most rows one stepper takes (the extension's row offsets are 64-bit; this keeps the
arrays' byte sizes far from overflow on any platform)."""


def available() -> bool:
    """Whether the extension is built and matches the pin it runs with."""
    return _stepper is not None and _stepper.PINOCCHIO_VERSION == pin.__version__


def unavailable_reason() -> str:
    """Why :func:`available` is false, one line ("" when it is true)."""
    if _stepper is None:
        return (
            f"pinarm's compiled stepper is not built ({IMPORT_ERROR}); install pinarm with pip "
            "(pip install -e . compiles it) or pass backend='numpy'"
        )
    if _stepper.PINOCCHIO_VERSION != pin.__version__:
        return (
            f"pinarm's compiled stepper was built against pin {_stepper.PINOCCHIO_VERSION} but pin "
            f"{pin.__version__} is installed; reinstall pinarm (pip install -e .) or install "
            f"pin=={_stepper.PINOCCHIO_VERSION}"
        )
    return ""


def _array(x: Any, name: str, shape: tuple[int, ...], dtype: type = np.float64) -> np.ndarray:
    """``x`` as a C-ordered array of ``dtype`` and ``shape`` (a copy only when needed)."""
    if not isinstance(x, np.ndarray):
        raise ConfigurationError(f"{name}: expected a numpy array, got {type(x).__name__}")
    if x.shape != shape:
        raise ShapeError(name, shape, x.shape)
    if x.dtype != dtype or not x.flags.c_contiguous:
        return np.ascontiguousarray(x, dtype=dtype)
    return x


_F64 = np.dtype(np.float64)


def _fast(x: Any, name: str, shape: tuple[int, ...]) -> np.ndarray:
    """:func:`_array` with the common case (already right) first."""
    if type(x) is np.ndarray and x.shape == shape and x.dtype == _F64 and x.flags.c_contiguous:
        return x
    return _array(x, name, shape)


def _out(x: Any, name: str, shape: tuple[int, ...]) -> np.ndarray:
    """An output array of ``shape``: ``x`` itself when the extension can write it in place."""
    if type(x) is np.ndarray and x.shape == shape and x.dtype == _F64 and x.flags.carray:
        return x
    if not isinstance(x, np.ndarray):
        raise ConfigurationError(f"{name}: expected a numpy array, got {type(x).__name__}")
    if x.shape != shape:
        raise ShapeError(name, shape, x.shape)
    if x.dtype != np.float64 or not x.flags.writeable:
        raise ConfigurationError(f"{name}: expected a writeable float64 array, got {x.dtype}")
    return x if x.flags.c_contiguous else np.empty(shape)


class CompiledStepper:
    """The compiled :class:`~pinarm.simulation.plant.seam.Stepper` (see the module docstring)."""

    def __init__(self, plant: PlantRows) -> None:
        if not available():
            raise ConfigurationError(unavailable_reason())
        models = plant.models
        if not isinstance(models, tuple) or not models:
            raise ConfigurationError("plant.models: expected a non-empty tuple of pinocchio.Model")
        for i, m in enumerate(models):
            if not isinstance(m, pin.Model):
                raise ConfigurationError(
                    f"plant.models[{i}]: expected a pinocchio.Model, got {type(m).__name__}"
                )
        nq, nv = int(models[0].nq), int(models[0].nv)
        for i, m in enumerate(models):
            if (m.nq, m.nv) != (nq, nv):
                raise ConfigurationError(
                    f"plant.models[{i}] has nq = {m.nq}, nv = {m.nv}, models[0] nq = {nq}, "
                    f"nv = {nv}: every row's plant must be the same arm"
                )
        group = np.asarray(plant.group)
        if group.ndim != 1 or not np.issubdtype(group.dtype, np.integer):
            raise ConfigurationError(f"plant.group: expected (B,) integers, got {group.dtype}")
        if len(group) == 0:
            raise ConfigurationError("plant.group: a stepper needs at least one row (B = 0)")
        if len(group) > MAX_ROWS:
            raise ConfigurationError(f"plant.group: {len(group)} rows, at most {MAX_ROWS}")
        if group.min() < 0 or group.max() >= len(models):
            raise ConfigurationError(
                f"plant.group: every entry must index plant.models (0..{len(models) - 1})"
            )
        if plant.integrator not in ("rk4", "euler"):
            raise ConfigurationError(
                f"plant.integrator: expected 'rk4' or 'euler', got {plant.integrator!r}"
            )
        dt = float(plant.dt)
        if not (np.isfinite(dt) and dt > 0.0):
            raise ConfigurationError(f"plant.dt: expected a finite step > 0, got {plant.dt!r}")
        threads = plant.threads
        if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
            raise ConfigurationError(f"plant.threads: expected a count >= 1, got {threads!r}")
        rows = len(group)
        fr = plant.friction
        self._fr_all: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        if fr is not None:
            arrays = [_array(getattr(fr, k), f"friction.{k}", (rows, nv)) for k in
                      ("viscous", "coulomb", "v_s")]  # fmt: skip
            if not all(np.isfinite(a).all() for a in arrays) or (arrays[2] <= 0).any():
                raise ConfigurationError(
                    "friction: viscous and coulomb must be finite, v_s finite and > 0"
                )
            self._fr_all = (-arrays[0], -arrays[1], 1.0 / arrays[2])
        st = plant.stops
        self._stops: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        if st is not None:
            lo = _array(st.lower, "stops.lower", (nq,))
            hi = _array(st.upper, "stops.upper", (nq,))
            vi = _array(st.v_index, "stops.v_index", (nq,), np.int64)
            limited = np.isfinite(lo) | np.isfinite(hi)
            if np.isnan(lo).any() or np.isnan(hi).any() or (lo > hi).any():
                raise ConfigurationError("stops: lower and upper must be numbers, lower <= upper")
            if (vi < -1).any() or (vi >= nv).any() or (limited & (vi < 0)).any():
                raise ConfigurationError(
                    f"stops.v_index: each limited coordinate needs a velocity index in 0..{nv - 1}"
                )
            self._stops = (lo, hi, vi)
        self.plant = plant
        self.nq, self.nv = nq, nv
        self.group = group.astype(np.int64)
        self.rk4 = plant.integrator == "rk4"
        self.dt = dt
        self.threads = int(threads)
        self.ext = _stepper.Plants(list(models), self.threads, self.rk4, dt, _BOUND2)
        self.set_rows(np.arange(rows, dtype=np.intp))

    def set_rows(self, rows: np.ndarray) -> None:
        """The rows still running (increasing indices into ``plant.group``)."""
        rows = np.asarray(rows)
        if rows.ndim != 1 or not np.issubdtype(rows.dtype, np.integer) or len(rows) == 0:
            raise ConfigurationError("set_rows: expected a non-empty (b,) array of row indices")
        if rows[0] < 0 or rows[-1] >= len(self.group) or (np.diff(rows) <= 0).any():
            raise ConfigurationError(
                f"set_rows: row indices must increase within 0..{len(self.group) - 1}"
            )
        self.rows = rows
        self.b = len(rows)
        self.nt = max(1, min(self.threads, self.b // ROWS_PER_THREAD))
        fr = self._fr_all
        self.fr = None if fr is None else tuple(np.ascontiguousarray(x[rows]) for x in fr)
        st = self._stops
        self.ext.configure(
            np.ascontiguousarray(self.group[rows]), *(self.fr or (None, None, None)),
            *(st or (None, None, None)),
        )  # fmt: skip

    def step_interval(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, ext: np.ndarray | None, n: int,
        advance: bool, Q: np.ndarray, V: np.ndarray, A: np.ndarray, F: np.ndarray | None,
        at: int = 0,
    ) -> Interval:  # fmt: skip
        """See :meth:`pinarm.simulation.plant.seam.Stepper.step_interval`."""
        b, nq, nv = self.b, self.nq, self.nv
        if type(n) is not int or n < 1:  # the loop's plain ints pass at once
            if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
                raise ConfigurationError(f"n: expected a sample count >= 1, got {n!r}")
            n = int(n)
        if type(at) is not int or at < 0:
            if isinstance(at, bool) or not isinstance(at, (int, np.integer)) or at < 0:
                raise ConfigurationError(f"at: expected a sample index >= 0, got {at!r}")
            at = int(at)
        if isinstance(Q, np.ndarray) and len(Q) != n:  # a whole record: this interval's samples
            Q, V, A = Q[at : at + n], V[at : at + n], A[at : at + n]
            F = None if F is None else F[at : at + n]
        q, v, tau = _fast(q, "q", (b, nq)), _fast(v, "v", (b, nv)), _fast(tau, "tau", (b, nv))
        if ext is not None:
            ext = _array(ext, "ext", (n, b, nv))
        Qc, Vc, Ac = _out(Q, "Q", (n, b, nq)), _out(V, "V", (n, b, nv)), _out(A, "A", (n, b, nv))
        if self.fr is not None and F is None:
            raise ConfigurationError("F: the plant has friction, so F (n, b, nv) is required")
        Fc = None if self.fr is None else _out(F, "F", (n, b, nv))
        hit = hit_v = None
        if self._stops is not None:
            hit = np.empty((n, b, nq), dtype=np.int8)
            hit_v = np.empty((n, b, nq))
        q_end, v_end = np.empty((b, nq)), np.empty((b, nv))
        failed = np.empty(b, dtype=np.int64)
        n_failed, n_hits = self.ext.step(
            q, v, tau, ext, n, advance is True or bool(advance), Qc, Vc, Ac, Fc, hit, hit_v,
            q_end, v_end, failed, self.nt,
        )  # fmt: skip
        if Qc is not Q or Vc is not V or Ac is not A or Fc is not F:
            for mine, theirs in ((Qc, Q), (Vc, V), (Ac, A), (Fc, F)):
                if mine is not theirs:
                    theirs[...] = mine  # type: ignore[index]
        hits, hv = _NO_HITS, _NO_HIT_V
        if n_hits and hit is not None and hit_v is not None:
            j, r, iq = np.nonzero(hit)
            hits = np.column_stack((j + 1, r, iq)).astype(np.intp)
            hv = hit_v[j, r, iq]
        return Interval(q_end, v_end, failed.astype(np.intp) if n_failed else None, hits, hv)

    def forward_dynamics(
        self, row: int, q: np.ndarray, v: np.ndarray, tau: np.ndarray, world: bool = False
    ) -> np.ndarray:
        """ABA (or the mimic projection) of row ``row``'s plant at one state, (nv,) [rad/s²].

        For the adaptive integrator, which keeps scipy's ``solve_ivp`` and calls this in its
        right-hand side (``world=False``: the convention of ``pin.aba``'s default)."""
        out = np.empty(self.nv)
        g = int(self.group[row])
        self.ext.accel(
            g, _array(q, "q", (self.nq,)), _array(v, "v", (self.nv,)),
            _array(tau, "tau", (self.nv,)), out, bool(world),
        )  # fmt: skip
        return out
