"""Mesh files that exist but cannot be loaded: skipped with one warning line, the rest loads."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import pinarm
from pinarm.errors import MeshLoadWarning
from viz_support import _joint, _link, write_stl


def _urdf(folder: Path, bad: str) -> Path:
    """Two links with the good tetrahedron each; link2 also has a visual mesh named ``bad``."""
    write_stl(folder / "good.stl")
    good = '<visual><geometry><mesh filename="good.stl"/></geometry></visual>'
    broken = f'<visual><geometry><mesh filename="{bad}"/></geometry></visual>'
    parts = [
        '<robot name="r">',
        '<link name="base"/>',
        _link("link1", good),
        _joint(0, "base", "link1"),
        _link("link2", broken + good),
        _joint(1, "link1", "link2"),
        "</robot>",
    ]
    path = folder / "r.urdf"
    path.write_text("\n".join(parts))
    return path


def _visual_files(arm: pinarm.Arm) -> list[str]:
    return [Path(g.meshPath).name for g in arm.visual_model.geometryObjects]


@pytest.mark.parametrize(
    ("name", "content"),
    [("bad.stl", "x\n"), ("../" * 12 + "etc/passwd", None), ("bad.dae", "x\n")],
    ids=["corrupt-stl", "passwd", "corrupt-dae"],
)
def test_unloadable_mesh_is_skipped_with_a_warning_naming_file_and_link(
    tmp_path: Path, name: str, content: str | None
) -> None:
    """A corrupt mesh, or a name that reaches /etc/passwd, costs only its visual: one
    MeshLoadWarning names the file and the link, and both good meshes load."""
    if content is not None:
        (tmp_path / name).write_text(content)
    if not (tmp_path / name).resolve().is_file():
        pytest.skip("no such file to point at")
    with pytest.warns(MeshLoadWarning) as record:
        arm = pinarm.load_arm(_urdf(tmp_path, name))
        files = _visual_files(arm)
    assert files == ["good.stl", "good.stl"]
    (warning,) = [w for w in record if issubclass(w.category, MeshLoadWarning)]
    message = str(warning.message)
    assert "link 'link2'" in message and Path(name).name in message and "\n" not in message


CLI = "import sys; from pinarm.cli import main; sys.exit(main(sys.argv[1:]))"


def test_info_and_animate_with_a_corrupt_mesh_warn_in_one_line(tmp_path: Path) -> None:
    """pinarm info and pinarm animate on a URDF with a corrupt mesh: exit status 0, and stderr is
    one warning line, naming the file and the link, with no C++ message."""
    (tmp_path / "bad.stl").write_text("x\n")
    urdf = _urdf(tmp_path, "bad.stl")
    out = tmp_path / "a.html"
    animate = ["animate", "--arm", str(urdf), "--duration", "0.2", "--out", str(out)]
    for args in (["info", str(urdf)], animate):
        done = subprocess.run(
            [sys.executable, "-c", CLI, *args], capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0, done.stderr
        assert done.stderr.count("\n") == 1, done.stderr
        assert "bad.stl" in done.stderr and "link 'link2'" in done.stderr
        assert "From file" not in done.stderr
    assert out.stat().st_size > 0
