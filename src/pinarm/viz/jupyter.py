"""Show a recording inline in Jupyter: an iframe whose ``srcdoc`` is the whole page, no server."""

from __future__ import annotations

import sys
import warnings

from pinarm.errors import PinarmError
from pinarm.viz.html import iframe
from pinarm.viz.recording import Recording


def in_kernel() -> bool:
    """Whether this code runs in a Jupyter (IPython) kernel, which can display HTML."""
    if "IPython" not in sys.modules:  # a kernel imports IPython before running any cell
        return False
    from IPython import get_ipython

    shell = get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def show(recording: Recording, *, height: int = 480) -> None:
    """Display ``recording`` once in the running notebook (returns nothing, so a bare
    ``show(rec)`` as a cell's last line does not render it a second time).

    Args:
        recording: from :func:`pinarm.viz.record` or :func:`pinarm.viz.record_comparison`.
        height: the iframe's height [px].

    Raises:
        PinarmError: no Jupyter kernel is running (a script, a terminal, plain IPython), so there
            is nowhere to show the page; write it with ``recording.save("run.html")`` instead.
    """
    if not in_kernel():
        raise PinarmError(
            "pinarm.viz.show: no Jupyter kernel is running, so there is nowhere to display the "
            "animation; write it with rec.save('run.html') and open that file in a browser"
        )
    from IPython.display import HTML, display

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "Consider using IPython.display.IFrame"
        obj = HTML(iframe(recording.html(), height=height))
    display(obj)
