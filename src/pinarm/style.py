"""How each controller looks, in figures and animations alike (no matplotlib, no meshcat).

One color and line style per controller kind (``"pid"``, ``"smc"``, ``"ctc"``, ``"none"``,
``"super-twisting"``, ``"integral-smc"``) and per
SMC switching function (``"sign"``, ``"sat"``, ``"tanh"``). Colors are matplotlib's ``tab:``
palette written as hex, so :mod:`matplotlib` takes them as they are and the animations turn them
into RGB with :func:`rgb`.
"""

from __future__ import annotations

from dataclasses import dataclass

from pinarm.errors import ConfigurationError

RGB = tuple[float, float, float]


@dataclass(frozen=True)
class LineStyle:
    """A line's look: ``color`` as ``#rrggbb`` and a matplotlib ``linestyle``."""

    color: str
    linestyle: str = "-"

    def kwargs(self) -> dict[str, str]:
        """Keyword arguments for matplotlib's ``plot``."""
        return {"color": self.color, "linestyle": self.linestyle}

    @property
    def rgb(self) -> RGB:
        """The color as RGB in [0, 1]."""
        return rgb(self.color)


PALETTE: dict[str, str] = {
    "blue": "#1f77b4",
    "orange": "#ff7f0e",
    "green": "#2ca02c",
    "red": "#d62728",
    "purple": "#9467bd",
    "brown": "#8c564b",
    "cyan": "#17becf",
    "gray": "#737373",
    "light gray": "#b8b8ad",
    "black": "#000000",
}
"""Every color pinarm draws with, by name: matplotlib's ``tab:`` colors, two grays and black.
Figures, the report and the animations take their colors from here."""

CONTROLLER_STYLES: dict[str, LineStyle] = {
    "pid": LineStyle(PALETTE["red"]),
    "smc": LineStyle(PALETTE["blue"]),
    "ctc": LineStyle(PALETTE["gray"], "--"),
    "none": LineStyle(PALETTE["light gray"]),  # the arm left to gravity
    "super-twisting": LineStyle(PALETTE["purple"], "-."),
    "integral-smc": LineStyle(PALETTE["cyan"], ":"),
}
"""By controller kind (the names of ``pinarm simulate --controller``)."""

SWITCHING_STYLES: dict[str, LineStyle] = {
    "sign": LineStyle(PALETTE["orange"]),
    "sat": LineStyle(PALETTE["blue"]),
    "tanh": LineStyle(PALETTE["green"], "--"),
    "super-twisting": CONTROLLER_STYLES["super-twisting"],
}
"""By the SMC's switching function (experiment D compares them; the super-twisting SMC, which
needs none, stands beside them)."""


def rgb(color: str) -> RGB:
    """``"#rrggbb"`` as RGB in [0, 1]."""
    h = color.lstrip("#")
    if len(h) != 6:
        raise ConfigurationError(f"color: expected #rrggbb, got {color!r}")
    return (int(h[0:2], 16) / 255, int(h[2:4], 16) / 255, int(h[4:6], 16) / 255)


CONTROLLER_COLORS: dict[str, RGB] = {kind: s.rgb for kind, s in CONTROLLER_STYLES.items()}
"""RGB in [0, 1] by controller kind, for the animations."""


RUN_TINTS: tuple[RGB, ...] = tuple(
    rgb(PALETTE[name]) for name in ("blue", "orange", "purple", "brown", "green")
)
"""The default tints of the arms in a comparison of runs that are not named controllers (a run
of a named controller takes its :data:`CONTROLLER_COLORS`)."""
