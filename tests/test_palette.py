"""One palette: the API's comparison colors, the CLI's plots and the report's figures agree."""

from __future__ import annotations

import pinarm
import pinarm.viz as viz
from pinarm.controllers.factory import kind_of, label
from pinarm.style import CONTROLLER_COLORS, CONTROLLER_STYLES, PALETTE, RUN_TINTS, rgb


def test_kind_of_inverts_label() -> None:
    """Every kind's display name (with or without a switching function) maps back to the kind."""
    for kind in CONTROLLER_STYLES:
        assert kind_of(label(kind)) == kind
    assert kind_of(label("smc", "tanh")) == "smc"
    assert kind_of("my controller") is None


def test_record_comparison_colors_runs_by_their_controller_as_the_report_does() -> None:
    """Without colors=, a PID run is the report's PID red and an SMC run its SMC blue; a second
    SMC and an unnamed controller take palette tints no other run has."""
    arm = pinarm.load_arm()
    pid = pinarm.simulate(arm, pinarm.PID(kp=50.0, ki=0.0, kd=10.0), None, duration=0.1)
    smc = pinarm.simulate(arm, pinarm.SlidingMode(arm, lam=5.0, k=5.0, phi=0.1), None, 0.1)
    rec = viz.record_comparison([(arm, pid, "a"), (arm, smc, "b"), (arm, smc, "c")])
    colors = [entry.color for entry in rec.legend]
    assert colors[0] == CONTROLLER_COLORS["pid"] == rgb(CONTROLLER_STYLES["pid"].color)
    assert colors[1] == CONTROLLER_COLORS["smc"]
    assert colors[2] in RUN_TINTS and len(set(colors)) == 3
    assert all(c.color in PALETTE.values() for c in CONTROLLER_STYLES.values())
