"""Write ``simulate_f9b2c64.npz``: the baseline's :func:`pinarm.simulate` on every case of
``cases.py``. Run it on the baseline code only:

    git worktree add /tmp/base17 f9b2c64
    PYTHONPATH=/tmp/base17/src python tests/baseline17/make_fixture.py
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

import pinarm

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from cases import arrays, cases  # noqa: E402


def main() -> None:
    assert "/tmp/base17/" in pinarm.__file__, f"run on the baseline, not {pinarm.__file__}"
    head = subprocess.run(["git", "-C", "/tmp/base17", "rev-parse", "HEAD"], capture_output=True,
                          text=True, check=True).stdout.strip()  # fmt: skip
    out: dict[str, np.ndarray] = {"commit": np.array(head)}
    for name, kwargs in cases():
        result = pinarm.simulate(**kwargs)
        out[f"{name}/message"] = np.array(result.message)
        out[f"{name}/events"] = np.array([(e.t, e.joint, e.kind, e.value) for e in result.events],
                                         dtype=object).astype(str)  # fmt: skip
        for field, value in arrays(result).items():
            out[f"{name}/{field}"] = value
    np.savez_compressed(HERE / "simulate_f9b2c64.npz", **out)
    print(f"{len([k for k in out if k.endswith('/n')])} cases from {head}")


if __name__ == "__main__":
    main()
