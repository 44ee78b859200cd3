"""The built wheel carries pinarm's URDFs and its compiled plant stepper, and finds both without
the source checkout."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A wheel of the project, built offline with the scikit-build-core, nanobind, pin and
    cmeel-eigen installed in the venv (the `test` extra), compiling ``pinarm._stepper``."""
    dist = tmp_path_factory.mktemp("dist")
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    offline = ["--no-deps", "--no-build-isolation", "--no-index"]
    build = subprocess.run(
        [*pip, "wheel", *offline, "-w", str(dist), str(ROOT)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert build.returncode == 0, build.stderr
    (path,) = dist.glob("pinarm-*.whl")
    return path


def test_wheel_contains_the_urdf(wheel: Path) -> None:
    """The wheel holds ``pinarm/urdf/two_link.urdf``, byte for byte the checkout's ``urdf/two_link.urdf``."""
    with zipfile.ZipFile(wheel) as zf:
        assert (
            zf.read("pinarm/urdf/two_link.urdf") == (ROOT / "urdf" / "two_link.urdf").read_bytes()
        )
        assert "pinarm/py.typed" in zf.namelist()
        assert any(n.startswith("pinarm/_stepper.") and n.endswith(".so") for n in zf.namelist())


def test_unpacked_wheel_loads_the_paper_arm(wheel: Path, tmp_path: Path) -> None:
    """Imported from the unpacked wheel (outside the checkout), ``load_arm()`` finds its own URDF
    and the compiled stepper loads (its libraries found through the pin wheel beside it)."""
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as zf:
        zf.extractall(site)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    # the editable install's import hook (scikit-build-core's) would map pinarm to the checkout
    code = (
        "import sys; sys.meta_path[:] = [f for f in sys.meta_path if 'ScikitBuild' not in "
        "type(f).__name__]; import pinarm, pinarm._stepper as s; print(pinarm.__file__); "
        "print(pinarm.load_arm().urdf_path); print(s.__file__)"
    )
    run = subprocess.run(
        [sys.executable, "-c", code],
        cwd=elsewhere,
        env={**os.environ, "PYTHONPATH": str(site)},
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    module, urdf, stepper = (Path(line) for line in run.stdout.splitlines())
    assert module.is_relative_to(site)
    assert stepper.is_relative_to(site / "pinarm")
    assert urdf == site / "pinarm" / "urdf" / "two_link.urdf"


def test_wheel_registers_the_pytest_plugin(wheel: Path) -> None:
    """The wheel's entry points name pinarm's pytest plugin (``pytest11``), so an installed pinarm
    gives every pytest run the ``pinarm_arm`` fixture and ``--pinarm-arm``."""
    import configparser

    with zipfile.ZipFile(wheel) as zf:
        (name,) = [n for n in zf.namelist() if n.endswith(".dist-info/entry_points.txt")]
        points = configparser.ConfigParser()
        points.read_string(zf.read(name).decode())
    assert points["pytest11"]["pinarm"] == "pinarm.testing.plugin"
    assert "pinarm/testing/plugin.py" in zf.namelist()
