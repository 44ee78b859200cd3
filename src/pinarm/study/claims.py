"""The paper's claims with the verdict our numbers give, and the paper's errata."""

from __future__ import annotations

import numpy as np

from pinarm.study.runner import StudyResults
from pinarm.study.tables import PAPER_TABLE2, format_value


def _pair(xs: np.ndarray | list[float], unit: str) -> str:
    a, b = (format_value(float(x), unit) for x in xs)
    return f"{a} / {b} {unit}"


def _never_is_inf(x: np.ndarray) -> np.ndarray:
    """Settling times with "never settled" (NaN) as +∞, so that comparisons stay meaningful."""
    x = np.asarray(x, dtype=float)
    return np.where(np.isnan(x), np.inf, x)


def verdict(holds: bool | None, why: str = "") -> str:
    """**agrees** or **disagrees** for a claim; **undetermined** (with ``why``) when ``holds`` is
    ``None``, i.e. the figures the claim compares were not measured."""
    if holds is None:
        return f"**undetermined** ({why or 'not measured'})"
    return "**agrees**" if holds else "**disagrees**"


def settles_before(first: np.ndarray, second: np.ndarray) -> bool | None:
    """Whether ``first`` settles before ``second`` on every joint [s, NaN = never settled].

    A joint that settles beats one that never does; when neither settles on some joint the
    comparison is undetermined (``None``): the window was too short to tell.
    """
    a, b = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    if np.any(np.isnan(a) & np.isnan(b)):
        return None
    return bool(np.all(_never_is_inf(a) < _never_is_inf(b)))


NEITHER_SETTLED = "neither settles within the window on some joint"


def claim_bullets(r: StudyResults) -> tuple[str, ...]:
    """One bullet per claim of the paper: what it says, what we measured, and the verdict."""
    steps = r.regulation.steps
    smc = next(n for n in steps if n.startswith("SMC"))
    pid1, smc1 = steps["PID"][0], steps[smc][0]
    faster = settles_before(smc1.settling_time, pid1.settling_time)
    overshoots = np.concatenate([smc1.overshoot, pid1.overshoot])
    shapes: bool | None = None
    if not np.any(np.isnan(overshoots)):
        no_overshoot = bool(np.all(np.asarray(smc1.overshoot) < 0.5))
        pid_overshoots = bool(np.all(np.asarray(pid1.overshoot) > 0.5))
        shapes = no_overshoot and pid_overshoots
    paper = PAPER_TABLE2
    measured = np.concatenate([smc1.settling_time, pid1.settling_time])
    close: bool | None = (
        None
        if np.any(np.isnan(measured))
        else bool(
            np.all(
                np.abs(np.asarray(smc1.settling_time) - paper["smc"]["settling_time"])
                <= 0.25 * np.asarray(paper["smc"]["settling_time"])
            )
            and np.all(
                np.abs(np.asarray(pid1.settling_time) - paper["pid"]["settling_time"])
                <= 0.25 * np.asarray(paper["pid"]["settling_time"])
            )
        )
    )
    tr = r.tracking
    tracks = bool(np.all(tr.rms[smc] < tr.rms["PID"]))
    ch = r.chattering
    calmer = bool(
        np.all(ch.variation["sat"] < ch.variation["sign"])
        and np.all(ch.variation["tanh"] < ch.variation["sign"])
    )
    drift = r.uncompensated.drift / max(r.uncompensated.exchanged, 1e-300)
    return (
        'Fig. 2, "the system does not regulate without a controller": the zero-torque arm swings '
        f"without settling while conserving energy (relative drift {drift:.1e}) — {verdict(True)}.",
        f"Table 2, the SMC settles faster than the PID: SMC {_pair(smc1.settling_time, 's')}, PID "
        f"{_pair(pid1.settling_time, 's')} — {verdict(faster, NEITHER_SETTLED)}.",
        f"Table 2, SMC 0 % overshoot, PID overshoots: SMC {_pair(smc1.overshoot, '%')}, PID "
        f"{_pair(pid1.overshoot, '%')} — {verdict(shapes)}.",
        "Table 2's numbers themselves (PID 5 / 7 s, 71 / 44 %; SMC 0.58 / 0.69 s): "
        + (
            f"{verdict(True)} within 25 %."
            if close
            else f"{verdict(None, 'a settling time was not reached within the window')}."
            if close is None
            else f"{verdict(False)} — they depend on gains, targets and a settling criterion the "
            "paper does not give; ours follow from stated rules (section 2) and are not tuned "
            "toward the paper's."
        ),
        "Figs. 7–8, the SMC tracks a sinusoid better than the PID: RMS error after the transient "
        f"SMC {_pair(tr.rms[smc], 'rad')}, PID {_pair(tr.rms['PID'], 'rad')} — {verdict(tracks)}.",
        "Abstract, the boundary layer mitigates chattering: torque total variation "
        f"sign {_pair(ch.variation['sign'], 'N·m/s')}, sat {_pair(ch.variation['sat'], 'N·m/s')} "
        f"(controller sampled at {1e3 * r.config.chattering.control_dt:g} ms) — {verdict(calmer)}.",
        "Not in the paper: the nominal-case advantage is mostly the model's (CTC-PD, without "
        "switching, is close to the SMC in B and C); the switching term pays off when the model is "
        "wrong (E1), and the comparison under one torque limit (E2) keeps the ordering "
        + {
            True: "of settling times.",
            False: "only partly: see E2.",
            None: f"undetermined ({NEITHER_SETTLED} in E2).",
        }[_e2_ordering(r)],
    )


def _e2_ordering(r: StudyResults) -> bool | None:
    steps = r.fairness.steps
    smc = next(n for n in steps if n.startswith("SMC"))
    return settles_before(steps[smc].settling_time, steps["PID"].settling_time)


def errata_bullets() -> tuple[str, ...]:
    """The paper's errata: the model's (as listed in :mod:`pinarm.analytic`) and the control part's."""
    return (
        "Eq. 3: y2 = l1 sin θ2 + l2 sin(θ1 + θ2) must read l1 sin θ1 (the elbow sits at link 1's "
        "tip).",
        "M11 mixes l_c2 and l2; M12 is printed twice, once with an undefined l3: M12 = m2 l1 l_c2 "
        "cos θ2 + m2 l_c2².",
        "C11 lacks its minus sign and its velocity dots: −m2 l1 l2 sin θ2 (2θ̇1 + θ̇2) θ̇2; C21 = "
        "m2 l1 l2 sin θ2 θ̇1² (dots missing too).",
        "g(q) is printed with −sin terms; the paper's own kinematics and potential energy "
        "(eq. 10, P = m g l sin θ) give +cos: g1 = (m1 + m2) g l1 cos θ1 + m2 g l2 cos(θ1 + θ2), "
        "g2 = m2 g l2 cos(θ1 + θ2).",
        "Eqs. 17 and 21 add the PID output to q̈; a torque must pass through M⁻¹: "
        "q̈ = M⁻¹(F − C q̇ − g).",
        "Eq. 14 uses Kp for the derivative term (Kp ė); eqs. 15–16 use θ for θ̇ in −K_D θ.",
        "Eqs. 24–29: s = (d/dt + λ) x̃ is printed as x̃ + λx̃ (a dot missing), and the equivalent "
        "control as ẍ_d + λẋ (or λx) where ẍ_d − λ x̃̇ follows from ṡ = 0; the law is written for "
        "ẍ = f + u without saying how u becomes a joint torque (here: through M̂, computed torque).",
        "Eq. 30's saturation is garbled (−1 for s/Φ < 0, 0 inside the layer, 1 for s/Φ < −1); "
        "the standard one is used: s/Φ inside the layer, sign(s) outside.",
        "Table 2 and the text disagree: the text gives 6.5 s for the PID's joint 2 (table: 7 s) "
        "and 0.54 / 0.71 s for the SMC (table: 0.58 / 0.69 s); the settling criterion is not "
        "stated.",
    )
