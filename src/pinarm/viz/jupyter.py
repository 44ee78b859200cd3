"""Show a recording inline in Jupyter: an iframe whose ``srcdoc`` is the whole page, no server."""

from __future__ import annotations

import html as _html
import warnings

from pinarm.viz.recording import Recording


def iframe(page: str, *, height: int = 480) -> str:
    """An ``<iframe>`` element that holds ``page`` in its ``srcdoc`` attribute, HTML-escaped."""
    return (
        f'<iframe srcdoc="{_html.escape(page, quote=True)}" '
        f'style="width: 100%; height: {int(height)}px; border: none" '
        'sandbox="allow-scripts" title="pinarm animation"></iframe>'
    )


def show(recording: Recording, *, height: int = 480) -> None:
    """Display ``recording`` once in the running notebook (returns nothing, so a bare
    ``show(rec)`` as a cell's last line does not render it a second time).

    Args:
        recording: from :func:`pinarm.viz.record` or :func:`pinarm.viz.record_comparison`.
        height: the iframe's height [px].
    """
    from IPython.display import HTML, display

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "Consider using IPython.display.IFrame"
        obj = HTML(iframe(recording.html(), height=height))
    display(obj)
