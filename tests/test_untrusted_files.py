"""Package folders and meshes as an attacker would lay them out: a FIFO or /dev/zero named
package.xml, a planted package.xml, package://PKG/../.., symbolic-link cycles, a binary STL that
claims 40 M triangles, a NaN vertex. Each ends in a loaded arm (the bad geometry skipped with a
warning) or one named error, within seconds, never a hang or a raw exception."""

from __future__ import annotations

import os
import struct
import time
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pinarm
from pinarm.arm import limits
from pinarm.arm.packages import MAX_FOLDERS, PackageMap, walk
from pinarm.errors import MeshLoadWarning, MeshNotFoundWarning
from test_meshes import TRIANGLE_STL, mesh_paths, with_meshes, write

URL = "package://my_robot_description/meshes/tri.stl"


def package(folder: Path, name: str = "my_robot_description") -> Path:
    write(folder / "package.xml", f"<package format='3'><name>{name}</name></package>")
    return write(folder / "meshes" / "tri.stl", TRIANGLE_STL)


def test_a_fifo_named_package_xml_above_the_urdf_does_not_block(tmp_path: Path) -> None:
    """A FIFO planted as package.xml in a parent folder (a shared /tmp) is skipped at once."""
    (tmp_path / "shared").mkdir()
    os.mkfifo(tmp_path / "shared" / "package.xml")
    urdf = write(tmp_path / "shared" / "robot" / "arm.urdf", with_meshes("meshes/none.stl"))
    start = time.perf_counter()
    with pytest.warns(MeshNotFoundWarning):
        arm = pinarm.load_arm(urdf)
    assert arm.nv == 1 and time.perf_counter() - start < 10


def test_a_package_xml_that_is_dev_zero_or_huge_is_skipped(tmp_path: Path) -> None:
    """package.xml → /dev/zero, or a 3 MiB package.xml: not read whole, the load goes on."""
    zero = tmp_path / "z"
    package(zero)
    (zero / "package.xml").unlink()
    (zero / "package.xml").symlink_to("/dev/zero")
    big = tmp_path / "big"
    package(big)
    (big / "package.xml").write_bytes(
        b"<package><name>my_robot_description</name>" + b" " * 3 * 2**20
    )
    for folder in (zero, big):
        urdf = write(folder / "urdf" / "arm.urdf", with_meshes(URL))
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            arm = pinarm.load_arm(urdf)
        assert arm.nv == 1 and time.perf_counter() - start < 10


def test_the_users_folders_win_over_a_planted_package_xml(tmp_path: Path) -> None:
    """A package.xml of the same name planted above the URDF loses to the folder the user named
    (package_dirs, then a mapping)."""
    planted = package(tmp_path / "shared")
    mine = package(tmp_path / "mine" / "my_robot_description")
    urdf = write(tmp_path / "shared" / "robot" / "arm.urdf", with_meshes(URL))
    assert mesh_paths(pinarm.load_arm(urdf)) == [str(planted.resolve())]
    arm = pinarm.load_arm(urdf, package_dirs=[tmp_path / "mine"])
    assert mesh_paths(arm) == [str(mine.resolve())]
    arm = pinarm.load_arm(urdf, package_dirs={"my_robot_description": mine.parents[1]})
    assert mesh_paths(arm) == [str(mine.resolve())]


def test_a_package_path_never_leaves_its_package(tmp_path: Path) -> None:
    """package://PKG/../../secret.stl and a symbolic link out of the package do not resolve."""
    pkg = tmp_path / "ws" / "my_robot_description"
    package(pkg)
    write(tmp_path / "secret.stl", TRIANGLE_STL)
    (pkg / "meshes" / "out.stl").symlink_to(tmp_path / "secret.stl")
    urdf = write(pkg / "urdf" / "arm.urdf", with_meshes(
        "package://my_robot_description/../../secret.stl",
        "package://my_robot_description/meshes/out.stl",
    ))  # fmt: skip
    with pytest.warns(MeshNotFoundWarning) as caught:
        arm = pinarm.load_arm(urdf)
    assert mesh_paths(arm) == [] and len(caught) == 2


def test_a_symlink_cycle_and_a_wide_tree_end_the_search(tmp_path: Path) -> None:
    """A workspace whose folders link to their parents is walked once per real folder; a tree
    wider than MAX_FOLDERS is cut there."""
    root = tmp_path / "ws"
    (root / "a" / "b").mkdir(parents=True)
    (root / "a" / "b" / "up").symlink_to(root)
    (root / "a" / "loop").symlink_to(root / "a")
    seen = list(walk(root, 10))
    assert len(seen) == len({p.resolve() for p in seen}) == 3
    start = time.perf_counter()
    assert PackageMap(None, roots=[root]).find("nothing_here") is None
    assert time.perf_counter() - start < 5
    assert len(list(walk(root, 10, max_folders=2))) == 2
    assert MAX_FOLDERS >= 1000


def test_ament_prefix_path_is_searched(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """ROS 2: PREFIX/share/PKG of AMENT_PREFIX_PATH holds the package."""
    mesh = package(tmp_path / "install" / "share" / "my_robot_description")
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path / "install"))
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    urdf = write(tmp_path / "elsewhere" / "arm.urdf", with_meshes(URL))
    assert mesh_paths(pinarm.load_arm(urdf)) == [str(mesh.resolve())]


def test_a_stl_header_claiming_40_million_triangles_is_skipped(tmp_path: Path) -> None:
    """A binary STL whose header claims 40 M triangles: skipped with a warning naming the limit,
    before any loader allocates for it (was 21 s and 3.4 GB)."""
    path = tmp_path / "huge.stl"
    path.write_bytes(b"\0" * 80 + struct.pack("<I", 40_000_000) + b"\0" * 50)
    urdf = write(tmp_path / "arm.urdf", with_meshes(str(path)))
    start = time.perf_counter()
    with pytest.warns(MeshLoadWarning, match="max_mesh_triangles"):
        arm = pinarm.load_arm(urdf)
    assert arm.nv == 1 and time.perf_counter() - start < 10


def test_the_mesh_size_limit_is_adjustable(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """limits.max_mesh_bytes below a mesh's size skips it; the default loads it."""
    mesh = write(tmp_path / "tri.stl", TRIANGLE_STL)
    urdf = write(tmp_path / "arm.urdf", with_meshes(str(mesh)))
    assert mesh_paths(pinarm.load_arm(urdf)) == [str(mesh.resolve())]
    monkeypatch.setattr(limits, "max_mesh_bytes", 10)
    with pytest.warns(MeshLoadWarning, match="max_mesh_bytes"):
        assert mesh_paths(pinarm.load_arm(urdf)) == []


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
def test_a_nan_vertex_skips_that_visual_and_record_works(tmp_path: Path, binary: bool) -> None:
    """A mesh with a NaN vertex: its visual is skipped with a warning; viz.record of the arm
    works (it raised a raw ValueError)."""
    path = tmp_path / "nan.stl"
    if binary:
        tri = struct.pack("<3f", 0, 0, 1) + struct.pack("<9f", 0, 0, 0, float("nan"), 0, 0, 0, 1, 0)
        path.write_bytes(b"\0" * 80 + struct.pack("<I", 1) + tri + b"\0\0")
    else:
        path.write_text(TRIANGLE_STL.replace("vertex 0.1 0 0", "vertex nan 0 0"))
    urdf = write(tmp_path / "arm.urdf", with_meshes(str(path)))
    with pytest.warns(MeshLoadWarning, match="not a finite number"):
        arm = pinarm.load_arm(urdf)
    assert mesh_paths(arm) == []
    result = pinarm.simulate(arm, lambda t, q, v, ref: [0.0], pinarm.Step([0.1]), 0.05)
    page = pinarm.viz.record(arm, result).html()
    assert "<html" in page.lower()


@st.composite
def layout(draw: st.DrawFn) -> list[tuple[str, str]]:
    """A random package tree: folders, package.xml files (good, empty, binary, huge claims),
    FIFOs and symbolic links (to parents, to siblings, dangling)."""
    names = st.sampled_from(["a", "b", "pkg", "my_robot_description", "meshes", "..x"])
    entries = []
    for _ in range(draw(st.integers(1, 12))):
        depth = draw(st.lists(names, min_size=1, max_size=4))
        kind = draw(st.sampled_from(["dir", "xml", "badxml", "fifo", "uplink", "link", "dangling"]))
        entries.append(("/".join(depth), kind))
    return entries


def _make(root: Path, entries: list[tuple[str, str]]) -> None:
    for rel, kind in entries:
        path = root / rel
        if os.path.lexists(path / "package.xml"):
            continue  # never write into a FIFO made by an earlier entry (the test would block)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            if kind == "dir":
                path.mkdir(exist_ok=True)
            elif kind == "xml":
                path.mkdir(exist_ok=True)
                (path / "package.xml").write_text(f"<package><name>{path.name}</name></package>")
            elif kind == "badxml":
                path.mkdir(exist_ok=True)
                (path / "package.xml").write_bytes(b"\xff\x00<name>" * 100)
            elif kind == "fifo":
                path.mkdir(exist_ok=True)
                os.mkfifo(path / "package.xml")
            elif kind == "uplink":
                path.symlink_to(root)
            elif kind == "link":
                path.symlink_to(path.parent)
            else:
                path.symlink_to(root / "missing")
        except OSError:
            continue  # the name exists already as another kind


def _check_layout(tmp_path: Path, entries: list[tuple[str, str]]) -> None:
    import shutil

    root = tmp_path / "ws"
    shutil.rmtree(root, ignore_errors=True)
    root.mkdir()
    _make(root, entries)
    urdf = write(root / "arm.urdf", with_meshes(URL, "meshes/tri.stl"))
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            arm = pinarm.load_arm(urdf, package_dirs=[root])
        except pinarm.PinarmError:
            return
    assert arm.nv == 1
    for p in mesh_paths(arm):  # whatever resolved lies inside the workspace
        assert Path(p).resolve().is_relative_to(root.resolve())
    assert time.perf_counter() - start < 20


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(entries=layout())
def test_random_package_layouts_load_or_refuse(tmp_path: Path, entries: list) -> None:
    """Random layouts of folders, package.xml files, FIFOs and link cycles: the arm loads (or a
    PinarmError), in bounded time, every mesh found inside the workspace."""
    _check_layout(tmp_path, entries)


@pytest.mark.fuzz
@settings(
    max_examples=600, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(entries=layout())
def test_random_package_layouts_many(tmp_path: Path, entries: list) -> None:
    """The same at a large size (pytest -m fuzz)."""
    _check_layout(tmp_path, entries)
