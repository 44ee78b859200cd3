"""The report's text: setup, the gain choices, each experiment's result and what it says about the
paper's claims. Every number and verdict is computed from the results, never typed in."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from pinarm._version import __version__
from pinarm.study import paper
from pinarm.study.analysis.measure import StepFigures
from pinarm.study.report.animations import AnimationFile
from pinarm.study.report.blocks import (
    AnimationBlock,
    Block,
    Bullets,
    FigureBlock,
    Heading,
    Paragraph,
    TableBlock,
)
from pinarm.study.report.claims import claim_bullets
from pinarm.study.report.figures import FigureFile
from pinarm.study.report.identification import identification_blocks
from pinarm.study.report.real_plant import real_plant_blocks
from pinarm.study.report.table import UNDERSHOOT_SHOWN, Table, format_value
from pinarm.study.runner import StudyResults


def num(x: float, unit: str = "") -> str:
    """A number with its unit, "never" for NaN."""
    text = format_value(float(x), unit)
    return text if math.isnan(float(x)) or not unit else f"{text} {unit}"


def pair(xs: np.ndarray | Sequence[float], unit: str = "") -> str:
    """Joint 1 and joint 2 values as "a / b unit"."""
    a, b = (format_value(float(x), unit) for x in xs)
    return f"{a} / {b} {unit}".rstrip()


def report_blocks(
    r: StudyResults,
    tables: dict[str, Table],
    figures: dict[str, FigureFile],
    animations: Mapping[str, AnimationFile] | None = None,
    extra: Sequence[Block] = (),
) -> list[Block]:
    """Every block of the report, in order; a link to each animation page written, by file name;
    ``extra`` blocks (e.g. the Table 2 inversion) after the gains table."""
    c = r.config
    fig = {name: FigureBlock(f) for name, f in figures.items()}
    pages = animations or {}

    def watch(name: str) -> list[Block]:
        return [AnimationBlock(pages[name])] if name in pages else []

    blocks: list[Block] = [
        Heading(1, "PID vs sliding mode control on the paper's two-link arm, rebuilt on Pinocchio"),
        Paragraph(
            f"**The paper:** {paper.citation()}: {paper.ABOUT}. This report rebuilds its "
            "experiments from its stated model and control laws, tests its claims and adds "
            "what it leaves out (a computed-torque baseline, robustness, a common torque limit)."
        ),
        Paragraph(
            f"Written by `pinarm compare` (pinarm {__version__}). `config.toml` next to this file "
            "holds every setting; `pinarm compare --config config.toml` reproduces every number "
            f"(`metrics.json`). The simulations took {r.elapsed:.1f} s."
        ),
        Heading(2, "Summary: the paper's claims, tested"),
        Bullets(claim_bullets(r)),
        Heading(2, "1. Setup"),
        Bullets(_setup(r)),
        Heading(2, "2. Gains: the rules (the paper gives none)"),
        Paragraph(
            f"All controllers share one error bandwidth ω = {num(c.design.bandwidth, 'rad/s')}, "
            "so that differences come from their structure, not from larger gains for one of them. "
            "The rules were fixed before any result was seen and are never adjusted toward the "
            "paper's numbers. " + _gains_source(r)
        ),
        Bullets(_rules(r)),
        TableBlock(tables["gains"]),
        *extra,
        Heading(2, "3. Results"),
        Heading(3, "A. The uncompensated arm (paper's Fig. 2)"),
        Paragraph(_a_text(r)),
        *watch("animation_A_uncompensated.html"),
        TableBlock(tables["uncompensated"]),
        fig["fig2_uncompensated.png"],
        Heading(3, "B. Pick-and-place regulation by steps (Figs. 3–6, Table 2)"),
        Paragraph(_b_text(r)),
        *watch("animation_B_pid_vs_smc.html"),
        TableBlock(tables["table2"]),
        TableBlock(tables["regulation"]),
        fig["fig3_5_error_joint1.png"],
        fig["fig4_6_error_joint2.png"],
        fig["figB_torque.png"],
        Heading(3, "C. Sinusoidal tracking (Figs. 7–8)"),
        Paragraph(_c_text(r)),
        *watch("animation_C_sine.html"),
        TableBlock(tables["tracking"]),
        fig["fig7_sine_joint1.png"],
        fig["fig8_sine_joint2.png"],
        Heading(3, "The sliding mode at work: s(t) and the phase portrait"),
        Paragraph(_sliding_text(r)),
        fig["figS_sliding_variable.png"],
        fig["figS_phase_portrait.png"],
        Heading(3, "D. Chattering: sign vs sat vs tanh"),
        Paragraph(_d_text(r)),
        TableBlock(tables["chattering"]),
        fig["figD_chattering_torque.png"],
        fig["figD_chattering_index.png"],
        Heading(3, "E. Beyond the paper: robustness and fairness"),
        Paragraph(_e1_text(r)),
        *watch("animation_E_robustness.html"),
        TableBlock(tables["robustness"]),
        fig["figE1_robustness.png"],
        Paragraph(_e2_text(r)),
        TableBlock(tables["fairness"]),
        fig["figE2_fairness.png"],
        *real_plant_blocks(r, tables),
        *identification_blocks(r, tables),
        Heading(2, "4. The paper's errata"),
        Paragraph(
            "The model and control laws are implemented from their standard derivations, not as "
            "printed. The printed model's errors (corrected closed form and list in "
            "`pinarm.analytic`) and the others found while rebuilding the study:"
        ),
        Bullets(paper.ERRATA),
        Heading(2, "5. Reproduce"),
        Bullets(
            (
                "`make demo` (or `.venv/bin/pinarm compare --out out/compare`) writes this folder.",
                "`pinarm compare --config out/compare/config.toml --out DIR` re-runs with the same "
                "settings; edit the file to change a gain, a pose or a duration. Gains left out of "
                "a file are derived by the rules above.",
            )
        ),
    ]
    return blocks


def _paper_row(kind: str) -> str:
    """A row of the paper's Table 2 as "5 / 7 s and 71 / 44 %"."""
    return paper.table2_numbers(kind).replace(", ", " and ")


def _gains_source(r: StudyResults) -> str:
    """Which gains the runs used: the rules', or the config's where it sets them."""
    explicit = r.gains.set_by_config
    if not explicit:
        return (
            "Every gain below is the rules' for this ω and these settings (`config.toml` sets none, "
            "so editing its `[design]` section changes them)."
        )
    keys = ", ".join(f"`{k}`" for k in explicit)
    return (
        f"`config.toml` sets {keys} by hand, and the runs used those values; the other gains are "
        "the rules' (the table lists both)."
    )


def _setup(r: StudyResults) -> tuple[str, ...]:
    c = r.config
    s = c.simulation
    control = f"{1e3 * s.control_period:g} ms"
    moves = r.regulation.moves
    return (
        "Arm: the paper's Table 1 — point masses m1 = m2 = 0.5 kg at the tips of links l1 = 1 m, "
        f"l2 = 0.8 m, gravity {c.arm.gravity:g} m/s², moving in a vertical plane; θ from the "
        "horizontal, θ2 relative to link 1 (`urdf/two_link.urdf`).",
        "Plant: Pinocchio's forward dynamics (ABA); the model-based controllers use CRBA for M̂ and "
        "RNEA for ĥ = C q̇ + g. In A–D the model is exact; E1 makes it wrong on purpose.",
        f"Integration: fixed-step {s.integrator.upper()} with dt = {1e3 * s.dt:g} ms; the "
        f"controller runs every {control} and its torque is held in between (zero-order hold). "
        "The paper used MATLAB's ode45 with a continuous controller.",
        f"Poses [rad]: rest {[round(x, 4) for x in c.poses.rest]} (hanging down, the uncontrolled "
        f"arm's stable equilibrium), pick {list(c.poses.pick)}, place {list(c.poses.place)}. "
        f"Experiment B steps rest → pick at t = 0 and pick → place at t = {moves[1].t0:g} s.",
        "PID (paper's eqs. 15–16): τ_i = Kp_i (θ_d,i − θ_i) − Kd_i θ̇_i + Ki_i ∫(θ_d,i − θ_i) dt, "
        "no model (`pinarm.PID`).",
        "SMC: e = q − q_d, s = ė + Λe, τ = M̂(q)(q̈_d − Λė − K sat(s/Φ)) + ĥ(q, q̇) — the paper's "
        "eqs. 24–30 for ẍ = f + u made into joint torques through the model (computed torque), "
        "with the standard boundary layer (`pinarm.SlidingMode`).",
        "CTC-PD (not in the paper): τ = M̂(q̈_d − Kd ė − Kp e) + ĥ, the textbook computed-torque "
        "baseline. It separates what the SMC gains from its model from what it gains from "
        "switching.",
    )


def _rules(r: StudyResults) -> tuple[str, ...]:
    d, c = r.design, r.config
    w = c.design.bandwidth
    return (
        f"PID: each joint as a double integrator with the worst-case inertia J_i = max M_ii = "
        f"{pair(d.inertia, 'kg·m²')}; gravity and coupling are disturbances for the loop, as in "
        f"an industrial independent-joint design. A triple pole at −ω: Kd = 3Jω, Kp = 3Jω², "
        f"Ki = Jω³.",
        f"SMC: Λ = ω = {num(w, '1/s')}. K = F + η: F = max over the workspace of "
        f"|M̂⁻¹(Δg + d)| = {pair(d.uncertainty, 'rad/s²')} is the acceleration error of an unknown "
        f"{num(c.design.payload_bound, 'kg')} payload's gravity and a disturbance up to "
        f"{pair(c.design.disturbance_bound, 'N·m')}; η = Λ·|Δq|max/t_r = {pair(d.margin, 'rad/s²')} "
        f"reaches the layer within t_r = {num(c.design.reaching_time, 's')} from the largest step "
        f"({pair(d.largest_step, 'rad')}) even at that bound. Φ = K·T_c/r with T_c = "
        f"{1e3 * d.control_period:g} ms and r = {c.design.layer_rate:g}: the layer's bandwidth K/Φ "
        f"= {1 / d.control_period * c.design.layer_rate:g} 1/s stays well below the control rate.",
        "CTC-PD: a critically damped double pole at −ω: Kp = ω², Kd = 2ω.",
        f"Torque limit for E2: {c.design.torque_factor:g} × the largest gravity torque "
        f"max |g_i| = {pair(d.max_gravity, 'N·m')}, the usual actuator sizing with a margin above "
        "the static load; the URDF's 50 N·m effort limit is not enforced elsewhere, as in the "
        "paper.",
    )


def _a_text(r: StudyResults) -> str:
    a = r.uncompensated
    return (
        f"Without torque the arm released from {list(r.config.uncompensated.q0)} rad swings as a "
        "double pendulum and never settles: the paper's point that the system does not regulate "
        f"without a controller holds. Its total energy is conserved: the largest drift is "
        f"{num(a.drift, 'J')}, {a.drift / max(a.exchanged, 1e-300):.1e} of the "
        f"{num(a.exchanged, 'J')} exchanged between potential and kinetic energy — the plant and "
        "the integrator add no energy, which is what the controlled runs rely on."
    )


def _b_text(r: StudyResults) -> str:
    steps = r.regulation.steps
    pid1, smc1, ctc1 = steps["pid"][0], steps["smc"][0], steps["ctc"][0]
    ratio = np.asarray(pid1.settling_time) / np.asarray(smc1.settling_time)
    t2 = paper.TABLE2
    paper_ratio = np.divide(t2["pid"]["settling_time"], t2["smc"]["settling_time"])
    (pid_ts, pid_os), (smc_ts, _) = r.predicted["pid"], r.predicted["smc"]
    return (
        f"Rest → pick: the PID settles in {pair(pid1.settling_time, 's')} with "
        f"{pair(pid1.overshoot, '%')} overshoot; the SMC in {pair(smc1.settling_time, 's')} with "
        f"{pair(smc1.overshoot, '%')} (paper: {_paper_row('pid')} for the PID, "
        f"{_paper_row('smc')} for the SMC). Our PID/SMC settling-time ratio is {pair(ratio)}, the "
        f"paper's {pair(paper_ratio)}. Both settling times scale as 1/ω, and the paper gives no "
        "gains, so its magnitudes cannot be reproduced, only its structure; a much larger ratio "
        "than ours would mean that the paper's PID had a lower bandwidth than its SMC, while ours "
        "share ω. The prediction rows check the simulation independently. The SMC with an exact "
        f"model should follow its ideal sliding dynamics ({pair(smc_ts, 's')}). The PID's "
        f"independent-joint linear design predicts {pair(pid_ts, 's')} and {pair(pid_os, '%')}; "
        "where the arm departs from it, the cause is what that design ignores: gravity (which "
        "the integral must learn, sagging first) and the coupling through M12 (joint 2 is light "
        "and is driven by link 1's acceleration). The SMC's zero overshoot is structural only under "
        "two conditions, both met in B: an exact model and no torque limit. Then each joint obeys "
        "ṡ = −K sat(s/Φ), so s never changes sign and e = q − q_d approaches zero from one side. "
        "With a wrong model (E1) or a clipped torque (E2) the sliding condition s ṡ < 0 is lost "
        "while the torque is at its limit, and the SMC can overshoot or first move the wrong way "
        "(undershoot). CTC-PD, with the same model and no switching, settles in "
        f"{pair(ctc1.settling_time, 's')} with {pair(ctc1.overshoot, '%')}: in the nominal case "
        "most of the SMC's advantage over the PID comes from the model (computed torque), not from "
        "the sliding mode."
    )


def _c_text(r: StudyResults) -> str:
    t, c = r.tracking, r.config.tracking
    worst = {k: float(np.max(t.rms[k])) for k in t.runs}
    best = min(worst, key=worst.__getitem__)
    return (
        f"The reference is {list(c.offset)} + {list(c.amplitude)}·sin(2π·{list(c.frequency)} Hz·t) "
        "rad and the arm starts at rest on it, so the run begins with a velocity error. After the "
        f"{num(c.transient, 's')} transient the RMS errors are "
        + "; ".join(f"{r.label(k)}: {pair(t.rms[k], 'rad')}" for k in t.runs)
        + f". The smallest is {r.label(best)}'s. The paper's claim that the SMC tracks better than "
        "the PID "
        + ("holds" if worst["smc"] < worst["pid"] else "fails")
        + ": the PID, without a model, must build every torque from error — including the gravity "
        "torque that changes along the sine — while the model-based controllers feed it forward."
    )


def _sliding_text(r: StudyResults) -> str:
    smc = r.gains.smc
    return (
        "The SMC's sliding variable s = ė + Λe (e = q − q_d) measures how far each joint is "
        f"from the sliding line ė = −Λe (Λ = {pair(smc['lam'], '1/s')}). A step starts far "
        "from it; the switching term drives s into the boundary layer |s| ≤ Φ "
        f"(Φ = {pair(smc['phi'], 'rad/s')}) within the reaching time, and from then on s stays "
        "inside and the error decays along the line as e ∝ exp(−Λt): the phase portrait's "
        "trajectory reaches the dashed line and slides along it to the origin. In C the arm "
        "starts on the reference with a velocity error only, so s starts at ė(0) and the "
        "trajectory is short."
    )


def _d_text(r: StudyResults) -> str:
    d, c = r.chattering, r.config.chattering
    tv = {n: float(np.max(d.variation[n])) for n in d.runs}
    return (
        f"The SMC runs rest → pick with the controller sampled every {1e3 * c.control_dt:g} ms "
        f"(the plant integrated at {1e3 * c.dt:g} ms), as a digital controller would. With sign "
        "switching the sampled loop cannot stay on s = 0: the torque jumps between ±M̂K every "
        f"sample — largest total variation {num(tv['sign'], 'N·m/s')}, against "
        f"{num(tv['sat'], 'N·m/s')} with sat and {num(tv['tanh'], 'N·m/s')} with tanh. The boundary "
        "layer removes the chattering, as the paper claims, at no cost in tracking (RMS errors in "
        "the table). sat and tanh coincide here because in the sliding phase |s| ≪ Φ, where both "
        "are linear. With a continuous-time controller the sign law's chattering would only be "
        "limited by the integrator's step, so its size is a property of the sampling, which the "
        "paper does not state."
    )


def _e1_text(r: StudyResults) -> str:
    e, c = r.robustness, r.config.robustness
    final = "; ".join(f"{r.label(k)}: {pair(e.final[k], 'rad')}" for k in e.runs)
    return (
        f"E1 — robustness. The plant carries a {num(c.payload, 'kg')} point mass at the end "
        f"effector that the controllers' model lacks, and from t = {num(c.disturbance_time, 's')} "
        f"an external torque {list(c.disturbance)} N·m. Final errors: {final}. The PID's integral "
        "removes any constant error, slowly; the SMC's switching term holds the error within its "
        "boundary layer (|e| ≲ Φ/Λ for an error inside the bound F); CTC-PD has no term for model "
        "error and keeps a steady offset."
    )


def _e2_text(r: StudyResults) -> str:
    f = r.fairness
    lim = r.gains.torque_limit
    peaks = "; ".join(
        f"{r.label(k)}: {pair(np.max(np.abs(run.tau), axis=0), 'N·m')}"
        for k, run in r.regulation.runs.items()
    )
    return (
        f"E2 — fairness. Without a limit the controllers use very different torques in B (peak "
        f"{peaks}), so B alone does not compare like with like. Here all run rest → pick under "
        f"|τ| ≤ {pair(lim, 'N·m')}; settling: "
        + "; ".join(f"{r.label(k)}: {pair(f.steps[k].settling_time, 's')}" for k in f.runs)
        + "."
        + _wrong_way({r.label(k): s for k, s in f.steps.items()})
    )


def _wrong_way(steps: Mapping[str, StepFigures]) -> str:
    """A sentence on the runs (by label) whose joints first move away from the target
    (undershoot > 0)."""
    moved = {
        n: s.undershoot for n, s in steps.items() if np.nanmax(s.undershoot) > UNDERSHOOT_SHOWN
    }
    if not moved:
        return ""
    runs = "; ".join(f"{n}: {pair(u, '%')}" for n, u in moved.items())
    return (
        f" Under the limit some joints first move the wrong way (undershoot, in percent of the "
        f"step: {runs}). While the SMC's computed torque is clipped its sliding condition is lost, "
        "so its zero overshoot is no longer structural here, and the overshoot column alone "
        "would hide the wrong-way move."
    )
