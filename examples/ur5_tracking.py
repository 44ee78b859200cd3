"""Track a joint-space pick-and-place trajectory on a UR5 with the computed-torque SMC.

The controller believes the nominal UR5; the simulated plant carries a 2 kg payload at the tool
flange that the controller does not know. The sliding-mode switching term absorbs the mismatch.

Run: ``python examples/ur5_tracking.py [OUT_DIR]`` (writes ``ur5_tracking.png``; default ``out/``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import pinarm
from pinarm import metrics


def main(out_dir: Path) -> None:
    nominal = pinarm.load_arm("ur5")
    plant = nominal.with_payload(2.0)
    poses = {
        "home": np.zeros(6),
        "pick": np.array([0.6, -1.0, 1.2, -0.3, 0.5, 0.0]),
        "place": np.array([-0.8, -0.6, 0.8, 0.4, -0.5, 0.7]),
    }
    reference = pinarm.PickAndPlace(poses, move_time=1.5, dwell_time=0.5)
    smc = pinarm.SlidingMode(nominal, lam=10.0, k=20.0, phi=0.2, switching="sat")
    result = pinarm.simulate(plant, smc, reference, duration=6.0, dt=1e-3)
    if not result.success:
        raise SystemExit(f"simulation failed: {result.message}")

    tracking = metrics.tracking_metrics(result.t, result.e, after=0.0)
    peak = metrics.peak_torque(result.t, result.tau)
    print("UR5, SMC (sat) on the nominal model, plant with an unknown 2 kg payload, 6 s")
    print(
        f"{'joint':22s} {'RMS error [rad]':>16s} {'max error [rad]':>16s} {'peak |τ| [N·m]':>15s}"
    )
    for name, rms, mx, tau in zip(
        result.joint_names, tracking.rms, tracking.max, peak, strict=True
    ):
        print(f"{name:22s} {rms:16.2e} {mx:16.2e} {tau:15.1f}")

    fig, (ax_e, ax_tau) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, name in enumerate(result.joint_names):
        ax_e.plot(result.t, result.e[:, i], label=name)
        ax_tau.plot(result.t, result.tau[:, i], label=name)
    ax_e.set_ylabel("error q − q_d [rad]")
    ax_tau.set_ylabel("torque [N·m]")
    ax_tau.set_xlabel("t [s]")
    ax_e.legend(ncol=3, fontsize=8)
    ax_e.set_title("UR5 pick and place: computed-torque SMC, unknown 2 kg payload")
    for ax in (ax_e, ax_tau):
        ax.grid(True, alpha=0.3)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_dir / "ur5_tracking.png", dpi=110, bbox_inches="tight")
    print(f"wrote {out_dir / 'ur5_tracking.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out"))
