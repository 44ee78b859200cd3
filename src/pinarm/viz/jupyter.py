"""Show a recording inline in Jupyter: an iframe whose ``srcdoc`` is the whole page, no server."""

from __future__ import annotations

import sys
from typing import Any

from pinarm.errors import PinarmError
from pinarm.viz.html import iframe
from pinarm.viz.recording import Recording, inline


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
    from IPython.display import display

    display(_Inline(recording, iframe(recording.html(), height=height)))


class _Inline:
    """The iframe holding a page, for ``display``: one HTML element and one line of text."""

    def __init__(self, recording: Recording, element: str) -> None:
        self.recording = recording
        self.data = element

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, str]:
        return inline(self.recording, self.data)
