"""Random mutations of the paper's URDF: loading any of them raises nothing but a PinarmError.

Run as a script (``python tests/fuzz_urdf.py N SEED FOLDER``) so that a crash of the C++ parser
would end only that process; it prints one line ``loaded=… refused=…`` and exits 1 at the first
exception that is not a :class:`pinarm.PinarmError`.
"""

from __future__ import annotations

import re
import sys
import traceback
import warnings
from pathlib import Path

import numpy as np

import pinarm
from pinarm.arm import default_urdf

WEIRD_VALUES = ("nan", "inf", "-1", "0", "1e308", "-1e-300", "", "abc", "1 2", "0 0 0 0", "&amp;")
NUMBER = re.compile(r"-?\d+(\.\d+)?(e-?\d+)?")


def mutate(text: str, rng: np.random.Generator) -> str:
    """One random mutation: truncate, cut a span, swap lines, repeat a line, change a value."""
    kind = int(rng.integers(6))
    n = len(text)
    if kind == 0:
        return text[: int(rng.integers(n))]
    if kind == 1:
        i = int(rng.integers(n))
        return text[:i] + text[i + int(rng.integers(1, 200)) :]
    lines = text.splitlines()
    i, j = (int(x) for x in rng.integers(len(lines), size=2))
    if kind == 2:
        lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines)
    if kind == 3:
        lines.insert(i, lines[j])
        return "\n".join(lines)
    if kind == 4:
        numbers = list(NUMBER.finditer(text))
        m = numbers[int(rng.integers(len(numbers)))]
        value = str(rng.choice(WEIRD_VALUES))
        return text[: m.start()] + value + text[m.end() :]
    names = re.findall(r'"([a-z_0-9]+)"', text)
    old, new = (str(x) for x in rng.choice(names, size=2))
    return text.replace(f'"{old}"', f'"{new}"', int(rng.integers(1, 3)))


def main() -> int:
    """Load ``N`` mutations; report how many loaded and how many were refused."""
    n, seed, folder = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
    rng = np.random.default_rng(seed)
    original = default_urdf().read_text()
    loaded = refused = 0
    for k in range(n):
        path = folder / f"mutant_{k}.urdf"
        path.write_text(mutate(original, rng))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", pinarm.PinarmWarning)
                arm = pinarm.load_arm(path)
                arm.forward_dynamics(arm.neutral(), np.zeros(arm.nv), np.zeros(arm.nv))
                arm.visual_model  # noqa: B018 - builds the geometry, a second C++ parse
            loaded += 1
        except pinarm.PinarmError:
            refused += 1
        except Exception:
            print(f"{path}: not a PinarmError:\n{traceback.format_exc()}")
            return 1
    print(f"loaded={loaded} refused={refused}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
