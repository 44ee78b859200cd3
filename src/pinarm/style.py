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


CONTROLLER_STYLES: dict[str, LineStyle] = {
    "pid": LineStyle("#d62728"),  # tab:red
    "smc": LineStyle("#1f77b4"),  # tab:blue
    "ctc": LineStyle("#737373", "--"),  # gray 0.45
    "none": LineStyle("#b8b8ad"),  # a light neutral gray (the arm left to gravity)
    "super-twisting": LineStyle("#9467bd", "-."),  # tab:purple
    "integral-smc": LineStyle("#17becf", ":"),  # tab:cyan
}
"""By controller kind (the names of ``pinarm simulate --controller``)."""

SWITCHING_STYLES: dict[str, LineStyle] = {
    "sign": LineStyle("#ff7f0e"),  # tab:orange
    "sat": LineStyle("#1f77b4"),  # tab:blue
    "tanh": LineStyle("#2ca02c", "--"),  # tab:green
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


RUN_TINTS: tuple[RGB, ...] = (
    (0.12, 0.47, 0.71),  # tab:blue
    (1.0, 0.50, 0.05),  # tab:orange
    (0.58, 0.40, 0.74),  # tab:purple
    (0.55, 0.34, 0.29),  # tab:brown
)
"""The default tints of the arms in a comparison of runs that are not named controllers."""
