"""Watch the arm: meshcat recordings as self-contained HTML, a live viewer, Jupyter display.

>>> rec = pinarm.viz.record(arm, result)      # a SimulationResult, or t and q arrays
>>> rec.save("run.html")                      # one file, plays offline from file://
>>> pinarm.viz.show(rec)                      # inline in Jupyter
"""

from pinarm.viz import _quiet  # noqa: F401  (first: imports meshcat quietly)
from pinarm.viz.api import record, record_comparison
from pinarm.viz.jupyter import show
from pinarm.viz.live import LiveViewer, live
from pinarm.viz.recorder import Command, Recorder
from pinarm.viz.recording import LegendEntry, Recording

__all__ = [
    "Command",
    "LegendEntry",
    "LiveViewer",
    "Recorder",
    "Recording",
    "live",
    "record",
    "record_comparison",
    "show",
]
