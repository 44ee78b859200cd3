r"""A run's verdict in words: settled or not, limits hit, torque saturation, sampled stability.

:attr:`SimulationResult.success` only says the integration reached the end; :func:`verdict`
says whether the controller did its job.

**Sampled switching loop.** Inside the boundary layer the sliding-mode law with an exact model
makes each joint the linear loop

.. math::

    \ddot e = -\tfrac{K}{\Phi}\Lambda\,e - \big(\Lambda + \tfrac{K}{\Phi}\big)\dot e

(``"tanh"`` has the same slope at s = 0). Sampled with period T, zero-order hold and a
measurement delay of d periods, the state x = (e, ė) obeys
:math:`x_{k+1} = A x_k - B F x_{k-d}` with A = [[1, T], [0, 1]], B = (T²/2, T),
F = (ΛK/Φ, Λ + K/Φ); the loop is unstable when the spectral radius ρ of this 2(d+1)-state
map is ≥ 1 — the verdict computes ρ. For ΛT ≪ 1 the sliding variable alone obeys
:math:`s_{k+1} = s_k - g\,s_{k-d}` with g = K T / Φ, whose characteristic polynomial
:math:`z^{d+1} - z^d + g` has its roots inside the unit circle iff

.. math:: 0 < g < 2 \sin\!\frac{\pi}{2(2d + 1)}

(g < 2 without delay, g < 1 for one period, g < 0.618 for two): the bound reported. ``"sign"``
has no linear region: the sampled law chatters in a band |s| ≲ (d + 1) K T instead.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any, Protocol

import numpy as np

TAIL = 0.1
"""The share of the run (at the end) over which ``settled`` is judged."""


class LimitEvent(Protocol):
    """A limit hit as the verdict reads it (:class:`pinarm.simulation.plant.Event` has it)."""

    @property
    def joint(self) -> str: ...
    @property
    def kind(self) -> str: ...  # "lower", "upper" or "velocity"


class JudgedRun(Protocol):
    """What the verdict reads of a run (a :class:`~pinarm.simulation.SimulationResult` has it;
    ``position_units``, ``velocity_units``, ``joint_names``, ``switching_law`` and ``delay`` are
    read where present)."""

    @property
    def t(self) -> np.ndarray: ...  # sample times, shape (N,) [s]
    @property
    def e(self) -> np.ndarray: ...  # e = q ⊖ q_ref, shape (N, nv) [rad or m]
    @property
    def tau(self) -> np.ndarray: ...  # applied torque, shape (N, nv) [N·m or N]
    @property
    def tau_cmd(self) -> np.ndarray | None: ...  # the controller's, before the limit
    @property
    def success(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def events(self) -> Sequence[LimitEvent]: ...
    @property
    def control_dt(self) -> float: ...  # [s]


def switching_bound(delay: int) -> float:
    """The largest g = K T / Φ for which s_{k+1} = s_k − g s_{k−d} is stable (d = ``delay``)."""
    return 2.0 * math.sin(math.pi / (2.0 * (2 * delay + 1)))


def sampled_radius(lam: float, gain: float, period: float, delay: int) -> float:
    """ρ of the sampled boundary-layer loop of one joint (see the module docstring).

    Args:
        lam: Λ [1/s].
        gain: K / Φ [1/s].
        period: the control period T [s].
        delay: d, the measurement delay [periods].
    """
    T = period
    n = 2 * (delay + 1)
    F = np.array([lam * gain, lam + gain])
    A = np.zeros((n, n))
    A[0:2, 0:2] = [[1.0, T], [0.0, 1.0]]
    A[0:2, n - 2 : n] -= np.outer([T * T / 2.0, T], F)
    for j in range(delay):  # shift the delayed states down
        A[2 * j + 2 : 2 * j + 4, 2 * j : 2 * j + 2] = np.eye(2)
    return float(np.max(np.abs(np.linalg.eigvals(A))))


@dataclass(frozen=True)
class Verdict:
    """What a run shows.

    Attributes:
        ok: the run reached its end, settled, and no sampled-stability warning.
        completed: the integration reached the end (``result.success``).
        settled: max |e| over the last 10 % of the run ≤ ``band``.
        band: the band on every joint's |e|, in that joint's unit [rad or m].
        final_error: max_j |e_j| over the last 10 %, in the worst joint's unit [rad or m].
        units: the unit of the band and the error per joint (the result's position units).
        settle_time: the time from which max_j |e_j| stays ≤ band [s], or ``None``.
        limit_hits: the number of position-stop hits; ``velocity_excess``: of velocity-limit
            excesses.
        saturated: the share of samples with at least one joint at the torque limit [-].
        switching_gain: max_j K_j T / Φ_j of a sliding-mode controller, else ``None``.
        switching_bound: the bound on it for the run's delay (``None`` likewise).
        radius: the sampled loop's spectral radius ρ (worst joint), ``None`` without one.
        lines: the verdict in words, one finding per line.
    """

    ok: bool
    completed: bool
    settled: bool
    band: float
    final_error: float
    settle_time: float | None
    limit_hits: int
    velocity_excess: int
    saturated: float
    switching_gain: float | None
    switching_bound: float | None
    radius: float | None
    lines: tuple[str, ...]
    units: tuple[str, ...] = ()

    @property
    def headline(self) -> str:
        """The first finding, e.g. ``"settled within 0.01 rad at t = 1.2 s"`` (the unit is the
        joints': m for prismatic ones)."""
        return self.lines[0]

    def __str__(self) -> str:
        return "; ".join(self.lines)

    def as_dict(self) -> dict[str, Any]:
        """The verdict as JSON-ready values."""
        d = asdict(self)
        d["lines"] = list(self.lines)
        return d


def verdict(result: JudgedRun, band: float = 0.01) -> Verdict:
    """The verdict of a :class:`~pinarm.SimulationResult`.

    Args:
        result: the run.
        band: the settling band on every joint's |e| [rad for a revolute joint, m for a
            prismatic one: the joint's own unit, as the result's ``position_units`` say], > 0.
            The lines print it with that unit; for an arm of both kinds of joint, with each.

    Examples:
        >>> import pinarm
        >>> arm = pinarm.load_arm(gravity=9.8)
        >>> smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
        >>> run = pinarm.simulate(arm, smc, pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0]), 3.0)
        >>> print(pinarm.metrics.verdict(run).headline)
        settled within 0.01 rad at t = 1.459 s
    """
    t, e = np.asarray(result.t), np.abs(np.asarray(result.e))
    worst = e.max(axis=1) if e.size else np.zeros(0)
    n = t.shape[0]
    tail = worst[min(int(n * (1.0 - TAIL)), n - 1) :] if n else worst
    final = float(tail.max()) if tail.size else math.nan
    settled = bool(result.success and tail.size and final <= band)
    outside = np.flatnonzero(worst > band)
    settle_time = (
        None
        if not settled
        else float(t[0])
        if outside.size == 0
        else float(t[min(outside[-1] + 1, n - 1)])
    )
    units = _units(result, e.shape[1] if e.ndim == 2 else 0)
    lines = []
    if not result.success:
        lines.append(f"FAILED: {result.message}")
    elif settled:
        lines.append(f"settled within {_band(band, units)} at t = {settle_time:.4g} s")
    else:
        j = int(np.argmax(e[min(int(n * (1.0 - TAIL)), n - 1) :].max(axis=0))) if tail.size else 0
        which = "" if len(set(units)) <= 1 else f" ({_joint(result, j)})"
        lines.append(
            f"NOT SETTLED: max |e| = {final:.3g} {units[j] if units else 'rad'}{which} over the "
            f"last {TAIL:.0%} of the run (band {_band(band, units)})"
        )
    events = tuple(result.events)
    hits = sum(ev.kind in ("lower", "upper") for ev in events)
    fast = sum(ev.kind == "velocity" for ev in events)
    if hits:
        joints = sorted({ev.joint for ev in events if ev.kind in ("lower", "upper")})
        lines.append(f"joint limits hit {hits} time(s) ({', '.join(joints)})")
    if fast:
        lines.append(f"velocity limits exceeded {fast} time(s)")
    saturated = 0.0
    if result.tau_cmd is not None and n:
        saturated = float(np.mean(np.any(result.tau != result.tau_cmd, axis=1)))
        if saturated > 0:
            lines.append(f"torque saturated {saturated:.1%} of the time")
    gain, bound, radius = _sampled(result, lines)
    unstable = radius is not None and radius >= 1.0
    return Verdict(
        ok=bool(result.success and settled and not unstable),
        completed=bool(result.success),
        settled=settled,
        band=float(band),
        final_error=final,
        settle_time=settle_time,
        limit_hits=hits,
        velocity_excess=fast,
        saturated=saturated,
        switching_gain=gain,
        switching_bound=bound,
        radius=radius,
        lines=tuple(lines),
        units=units,
    )


def _units(result: JudgedRun, nv: int) -> tuple[str, ...]:
    """The position unit of each joint: the result's, or rad where it does not say."""
    given = tuple(getattr(result, "position_units", ()) or ())
    return given if len(given) == nv else ("rad",) * nv


def _band(band: float, units: tuple[str, ...]) -> str:
    """``"0.01 rad"``, or for joints of both kinds ``"0.01 rad on revolute, 0.01 m on prismatic
    joints"``."""
    kinds = list(dict.fromkeys(units)) or ["rad"]
    if len(kinds) == 1:
        return f"{band:g} {kinds[0]}"
    named = {"rad": "revolute", "m": "prismatic"}
    return ", ".join(f"{band:g} {u} on {named.get(u, u)}" for u in kinds) + " joints"


def _joint(result: JudgedRun, j: int) -> str:
    names = tuple(getattr(result, "joint_names", ()) or ())
    return names[j] if j < len(names) else f"joint {j + 1}"


def _sampled(
    result: JudgedRun, lines: list[str]
) -> tuple[float | None, float | None, float | None]:
    law = getattr(result, "switching_law", None)  # simulation's SwitchingLaw: lam, k, phi
    if law is None:
        return None, None, None
    T, d = float(result.control_dt), int(getattr(result, "delay", 0))
    if law.switching == "sign":
        band = float(np.max((d + 1) * law.k * T))
        kinds = list(dict.fromkeys(getattr(result, "velocity_units", ()) or ())) or ["rad/s"]
        lines.append(
            f"sign switching: s chatters in a band of about {band:.3g} {' or '.join(kinds)}"
        )
        return None, None, None
    ratio = law.k / law.phi
    gain, bound = float(np.max(ratio * T)), switching_bound(d)
    radius = max(
        sampled_radius(float(a), float(b), T, d) for a, b in zip(law.lam, ratio, strict=True)
    )
    if radius >= 1.0:
        lines.append(
            f"sampled switching loop likely UNSTABLE: K·T/Φ = {gain:.3g} (bound {bound:.3g} "
            f"for a delay of {d} period(s); spectral radius {radius:.3f} ≥ 1)"
        )
    return gain, bound, radius
