"""The paper's facts, written once: what it is, its Table 2, its printed claims and its errata.

Everything here is what the paper prints, not what the study measures. The CLI's summary line
(:func:`table2_text`), the claims' verdicts (:mod:`pinarm.study.report.claims`), the report's text
(:mod:`pinarm.study.report.text`), metrics.json's ``table2.paper`` and :mod:`pinarm.analytic` (the
closed-form model, which corrects the model's errata) all read this module.
"""

from __future__ import annotations

from collections.abc import Sequence

TITLE = (
    "Application of PID Controller and Nonlinear Sliding Mode Control on Two Link Robotic "
    "Manipulator"
)
"""The paper's title, as printed."""

AUTHORS: tuple[str, ...] = ()
"""The authors as the paper prints them: the copy the study was built from
(``pid_smc_two_link_paper.md``) prints none (no author line under its title)."""

PUBLISHED = "ISSN 2278-0181, Vol. 8 Issue 05, May-2019"
"""Where it appeared, as its page header prints it (the journal's ISSN, volume and issue)."""

ABOUT = (
    "a MATLAB/Simulink simulation study of a two-link planar arm with point masses (Table 1), "
    "modelled by Euler–Lagrange and moved between pick-and-place poses and along a sinusoid by "
    "an independent-joint PID and by a sliding mode controller (SMC) with a boundary layer. It "
    "reports settling times and overshoots (Table 2) and claims that the SMC settles faster and "
    "tracks better, and that its boundary layer removes chattering"
)
"""What the paper is and does, in two sentences (no final period)."""


def citation() -> str:
    """The paper named in one sentence: title, authors (or that none are printed), where."""
    authors = ", ".join(AUTHORS) if AUTHORS else "authors not printed in our copy"
    return f"“{TITLE}” ({authors}; {PUBLISHED})"


TABLE2: dict[str, dict[str, list[float]]] = {
    "pid": {"settling_time": [5.0, 7.0], "overshoot": [71.0, 44.0]},
    "smc": {"settling_time": [0.58, 0.69], "overshoot": [0.0, 0.0]},
}
"""The paper's Table 2 (step response characteristics), by controller kind: settling time [s] and
overshoot [%] of joint 1 and joint 2."""

TABLE2_UNITS = {"settling_time": "s", "overshoot": "%"}
"""The units of Table 2's columns."""

TEXT_SETTLING = {"pid": [5.0, 6.5], "smc": [0.54, 0.71]}
"""The settling times [s] the paper's text gives, which disagree with its own Table 2."""

TABLE2_TOLERANCE = 0.25
"""How close (relative) our settling times must be to Table 2's to count as reproducing them."""

CLAIMS = {
    "uncontrolled": 'Fig. 2, "the system does not regulate without a controller"',
    "faster": "Table 2, the SMC settles faster than the PID",
    "overshoot": "Table 2, SMC 0 % overshoot, PID overshoots",
    "tracking": "Figs. 7–8, the SMC tracks a sinusoid better than the PID",
    "chattering": "Abstract, the boundary layer mitigates chattering",
    "friction": 'Section III.B, the SMC is robust to "frictions which affect the stability"',
}
"""The paper's printed claims that the study tests, by key, as the report quotes them (Table 2's
numbers themselves are the claim :func:`table2_numbers` words)."""


def _pair(values: Sequence[float], unit: str) -> str:
    return " / ".join(f"{v:g}" for v in values) + f" {unit}"


def table2_numbers(kind: str) -> str:
    """One controller's row of Table 2 as text, e.g. ``"5 / 7 s, 71 / 44 %"``."""
    row = TABLE2[kind]
    return f"{_pair(row['settling_time'], 's')}, {_pair(row['overshoot'], '%')}"


def table2_text() -> str:
    """Table 2 in one line: ``"PID 5 / 7 s, 71 / 44 %; SMC 0.58 / 0.69 s, 0 / 0 %"``."""
    return "; ".join(f"{kind.upper()} {table2_numbers(kind)}" for kind in TABLE2)


MODEL_ERRATA = (
    "Eq. 3: y2 = l1 sin θ2 + l2 sin(θ1 + θ2) must read l1 sin θ1 (the elbow sits at link 1's tip).",
    "M11 mixes l_c2 and l2 (m2 (l1² + 2 l1 l_c2 cos θ2 + l2²) + m1 l1²; consistently m2 (l1² + "
    "2 l1 l_c2 cos θ2 + l_c2²) + m1 l_c1², equal for the point-mass arm); M12 is printed twice, "
    "once with an undefined l3: M12 = m2 l1 l_c2 cos θ2 + m2 l_c2².",
    "C11 lacks its minus sign and its velocity dots: −m2 l1 l2 sin θ2 (2θ̇1 + θ̇2) θ̇2; C21 = "
    "m2 l1 l2 sin θ2 θ̇1² (dots missing too).",
    "g(q) is printed with −sin terms; the paper's own kinematics and potential energy "
    "(eq. 10, P = m g l sin θ) give +cos: g1 = (m1 + m2) g l1 cos θ1 + m2 g l2 cos(θ1 + θ2), "
    "g2 = m2 g l2 cos(θ1 + θ2).",
    "Eqs. 17 and 21 add the PID output to q̈; a torque must pass through M⁻¹: q̈ = M⁻¹(F − C q̇ − g).",
)
"""The errata of the paper's model (section II), each with its correction; the corrected closed
form is :mod:`pinarm.analytic`, and :func:`pinarm.analytic.paper_printed_terms` evaluates the
printed equations literally."""

CONTROL_ERRATA = (
    "Eq. 14 uses Kp for the derivative term (Kp ė); eqs. 15–16 use θ for θ̇ in −K_D θ.",
    "Eqs. 24–29: s = (d/dt + λ) x̃ is printed as x̃ + λx̃ (a dot missing), and the equivalent "
    "control as ẍ_d + λẋ (or λx) where ẍ_d − λ x̃̇ follows from ṡ = 0; the law is written for "
    "ẍ = f + u without saying how u becomes a joint torque (here: through M̂, computed torque).",
    "Eq. 30's saturation is garbled (−1 for s/Φ < 0, 0 inside the layer, 1 for s/Φ < −1); "
    "the standard one is used: s/Φ inside the layer, sign(s) outside.",
    "Table 2 and the text disagree: the text gives "
    f"{TEXT_SETTLING['pid'][1]:g} s for the PID's joint 2 (table: {TABLE2['pid']['settling_time'][1]:g} s) "
    f"and {_pair(TEXT_SETTLING['smc'], 's')} for the SMC (table: "
    f"{_pair(TABLE2['smc']['settling_time'], 's')}); the settling criterion is not stated.",
)
"""The errata of the paper's control laws and results (sections III–IV)."""

ERRATA = MODEL_ERRATA + CONTROL_ERRATA
"""Every erratum, in the paper's order, as the report lists them."""
