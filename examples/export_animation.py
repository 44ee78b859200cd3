"""Export an animation of the paper's arm as one self-contained HTML file that plays offline.

PID and SMC run the same pick-and-place task; the page shows both arms side by side, tinted and
labelled, with the desired end-effector position and paths. Open the file in any browser (no
server, no network); "Open Controls" → Animations pauses, scrubs and replays.

Run: ``python examples/export_animation.py [OUT_DIR]`` (writes ``pid_vs_smc.html``; default ``out/``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import pinarm
import pinarm.viz


def main(out_dir: Path) -> None:
    arm = pinarm.load_arm(gravity=9.8)
    poses = {"home": [-np.pi / 2, 0.0], "pick": [0.3, 0.9], "place": [1.4, -0.6]}
    reference = pinarm.PickAndPlace(poses, move_time=1.5, dwell_time=1.0)
    controllers = {
        "PID": pinarm.PID(kp=60.0, ki=30.0, kd=15.0),
        "SMC": pinarm.SlidingMode(arm, lam=5.0, k=25.0, phi=1.0, switching="sat"),
    }
    runs = []
    for label, controller in controllers.items():
        result = pinarm.simulate(arm, controller, reference, duration=8.0)
        print(f"{label}: max |e| = {np.abs(result.e).max():.2e} rad")
        runs.append((arm, result, label))
    recording = pinarm.viz.record_comparison(runs, fps=30)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = recording.save(out_dir / "pid_vs_smc.html")
    print(f"wrote {path} ({Path(path).stat().st_size / 1e6:.2f} MB)")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out"))
