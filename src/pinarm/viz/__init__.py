"""Watch the arm: meshcat recordings as self-contained HTML, a live viewer, Jupyter display.

Record sample times and configurations (or a ``SimulationResult``) and write one page that plays
offline from ``file://``:

>>> import tempfile, numpy as np, pinarm, pinarm.viz
>>> arm = pinarm.load_arm()
>>> t = np.linspace(0.0, 2.0, 21)  # [s]
>>> rec = pinarm.viz.record(arm, t, np.c_[np.sin(t), 0.5 * t])  # q: shape (21, nq)
>>> with tempfile.TemporaryDirectory() as folder:
...     print(rec.save(f"{folder}/run.html").name)
run.html

The page has its own play/pause, time slider, speed and loop controls, and plots of the joint
errors, torques and sliding variable s(t) whose cursor follows the animation (click one to seek);
Collada meshes keep their materials' colors. In a notebook ``pinarm.viz.show(rec)`` (or a bare
``rec``) shows it inline; ``pinarm.viz.live(rec)`` plays it in a meshcat server on 127.0.0.1.
``pinarm.viz.record_batch(arm, batch_result)`` draws many rollouts of ``pinarm.simulate_batch`` in
one page: translucent ghosts, envelopes of e, τ and s, and a list to highlight one.
"""

from pinarm.viz import _quiet  # noqa: F401  (first: imports meshcat quietly)
from pinarm.viz.api import record, record_comparison
from pinarm.viz.batch import record_batch
from pinarm.viz.command import Command
from pinarm.viz.html import LegendEntry
from pinarm.viz.jupyter import show
from pinarm.viz.live import LiveViewer, live
from pinarm.viz.recorder import Recorder
from pinarm.viz.recording import Recording

__all__ = [
    "Command",
    "LegendEntry",
    "LiveViewer",
    "Recorder",
    "Recording",
    "live",
    "record",
    "record_batch",
    "record_comparison",
    "show",
]
