"""The notebooks run top to bottom headless, and are committed without outputs."""

from __future__ import annotations

import os
import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
TIME_LIMIT = 60.0


def test_there_are_three_notebooks() -> None:
    """The three notebooks of the guide exist."""
    names = {p.name for p in NOTEBOOKS}
    assert {"01_dynamics.ipynb", "02_pid_vs_smc.ipynb", "03_any_urdf_arm.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_stripped(path: Path) -> None:
    """A committed notebook holds no outputs and no execution counts, so diffs stay readable."""
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: a cell has outputs; strip them"
            assert cell.execution_count is None, f"{path.name}: a cell has an execution count"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs_top_to_bottom(path: Path, tmp_path: Path) -> None:
    """Every cell runs without error, headless (each cell within the time limit)."""
    nb = nbformat.read(path, as_version=4)
    os.environ.setdefault("MPLBACKEND", "Agg")
    client = NotebookClient(
        nb,
        timeout=TIME_LIMIT,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    )
    # nbclient mimics the Output widget (ipywidgets' interact draws into one) by sending its
    # state back to the kernel on the shell channel while it awaits the cell's reply on that same
    # channel; that reply is then sometimes seen only when the wait times out (jupyter/nbclient
    # #312: notebook 02's sliders cell took 599 s of 600). Without the mimicry the outputs land in
    # the cell, where the error check below sees them; the sliders are still built (checked).
    client.widget_registry = {}
    start = time.perf_counter()
    client.execute()
    print(f"{path.name}: {time.perf_counter() - start:.1f} s")
    errors = [
        out
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.outputs
        if out.output_type == "error"
    ]
    assert not errors
    if path.name.startswith("02"):
        models = {state.get("_model_name") for state in client.widget_state.values()}
        assert {"FloatSliderModel", "FloatLogSliderModel"} <= models
