"""Controller colors shared by the animations and the study's figures (no matplotlib import).

The values are matplotlib's named colors that ``pinarm.study.figures.STYLE`` uses: PID
``tab:red``, SMC ``tab:blue``, CTC-PD gray ``0.45``; the open-loop run (no controller, zero
torque) gets a light neutral gray.
"""

from __future__ import annotations

RGB = tuple[float, float, float]

CONTROLLER_COLORS: dict[str, RGB] = {
    "pid": (0xD6 / 255, 0x27 / 255, 0x28 / 255),  # tab:red, #d62728
    "smc": (0x1F / 255, 0x77 / 255, 0xB4 / 255),  # tab:blue, #1f77b4
    "ctc": (0.45, 0.45, 0.45),  # "0.45"
    "none": (0.72, 0.72, 0.68),
}
"""RGB in [0, 1] by controller kind (``pinarm animate --controller`` names)."""

_ALIASES = {"ctc-pd": "ctc", "zero": "none", "zero torque": "none"}


def controller_color(name: str) -> RGB | None:
    """The color of a controller kind (``"pid"``) or label (``"SMC (sat)"``), or ``None``."""
    key = name.strip().lower()
    key = _ALIASES.get(key, key)
    if key not in CONTROLLER_COLORS:
        key = _ALIASES.get(key.split(" ")[0], key.split(" ")[0])
    return CONTROLLER_COLORS.get(key)
