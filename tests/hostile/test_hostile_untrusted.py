"""The untrusted inputs around a URDF, tried as an attacker would, each in a child process with
a 3 GiB memory limit and a timeout (tests/hostile/sandbox.py): xacro programs, package folders,
meshes, batch and sweep sizes. Every case ends in a named PinarmError (or a load that skips the
bad part) within seconds, before any large allocation, without running a command or reading a
file outside the allowed folders."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
from sandbox import run_cases

HEAD = '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
ARM = (
    '<link name="base"/><link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" '
    'ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link><joint name="j" type="continuous">'
    '<parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>'
)
MARKER = "/tmp/pinarm-hostile-ran"
"""A file a hostile case tries to create: it must never exist afterwards."""


def _xacro(folder: Path, name: str, body: str) -> str:
    path = folder / f"{name}.urdf.xacro"
    path.write_text(HEAD + body + ARM + "</robot>")
    return f"pinarm.load_arm({str(path)!r})"


def _cases(folder: Path) -> dict[str, tuple[str, str]]:
    """name → (code, what the message must hold)."""
    cases: dict[str, tuple[str, str]] = {}
    x = {
        "xacro_os_system": (
            f'<link name="${{().__class__.__base__.__subclasses__()}}"/>'
            f"<link name=\"${{__import__('os').system('touch {MARKER}')}}\"/>",
            "not allowed",
        ),
        "xacro_power_tower": ('<link name="${9**9**9}"/>', "max_int_bits"),
        "xacro_big_string": ("<link name=\"${'a' * 10**10}\"/>", "max_items"),
        "xacro_doubling_macro": (
            '<xacro:macro name="b" params="n"><link name="l${n}"/><xacro:b n="${n+1}"/>'
            '<xacro:b n="${n+1}"/></xacro:macro><xacro:b n="0"/>',
            "xacro_limits",
        ),
        "xacro_include_etc_passwd": ('<xacro:include filename="/etc/passwd"/>', "outside"),
        "xacro_env_home": ('<link name="$(env HOME)"/>', "does not read the environment"),
        "xacro_yaml_outside": ("<link name=\"${load_yaml('/etc/hostname')}\"/>", "outside"),
    }
    for name, (body, needle) in x.items():
        cases[name] = (_xacro(folder, name, body), needle)
    fifo = folder / "fifo"
    fifo.mkdir()
    os.mkfifo(fifo / "parts.xacro")
    (fifo / "r.urdf.xacro").write_text(
        HEAD + '<xacro:include filename="parts.xacro"/>' + ARM + "</robot>"
    )
    cases["xacro_include_fifo"] = (f"pinarm.load_arm({str(fifo / 'r.urdf.xacro')!r})", "regular")
    bomb = folder / "bomb"
    bomb.mkdir()
    laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    )
    (bomb / "laughs.yaml").write_text(laughs)
    cases["xacro_yaml_alias_bomb"] = (
        _xacro(bomb, "r", "<link name=\"${len(str(load_yaml('laughs.yaml')))}\"/>"),
        "xacro_limits.max_yaml_values",
    )
    zero = folder / "zero"
    (zero / "robot").mkdir(parents=True)
    (zero / "package.xml").symlink_to("/dev/zero")
    (zero / "robot" / "arm.urdf").write_text(
        '<robot name="r">' + ARM.replace("<inertia ixx", "<inertia ixx") + "</robot>"
    )
    cases["package_xml_dev_zero"] = (
        f"result = pinarm.load_arm({str(zero / 'robot' / 'arm.urdf')!r}).nv",
        "1",
    )
    stl = folder / "huge.stl"
    stl.write_bytes(b"\0" * 80 + (40_000_000).to_bytes(4, "little") + b"\0" * 50)
    mesh_arm = folder / "mesh_arm.urdf"
    mesh_arm.write_text(
        '<robot name="r">'
        + ARM.replace("</inertial>", f'</inertial><visual><geometry><mesh filename="{stl}"/>'
                      "</geometry></visual>")
        + "</robot>"
    )  # fmt: skip
    cases["stl_40M_triangles"] = (
        f"import warnings\nwith warnings.catch_warnings(record=True) as w:\n"
        f"    warnings.simplefilter('always')\n"
        f"    arm = pinarm.load_arm({str(mesh_arm)!r})\n"
        "result = [str(x.message) for x in w]",
        "max_mesh_triangles",
    )
    setup = (
        "import numpy as np\narm = pinarm.load_arm()\n"
        "smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)\nstep = pinarm.Step([0.8, 0.4])\n"
    )
    cases["batch_1e7_final"] = (
        setup + "pinarm.simulate_batch(arm, smc, step, 1.0, q0=np.zeros((10**7, 2)), keep='final')",
        "MAX_ROLLOUTS",
    )
    cases["sensor_delay_1e9"] = (
        setup + "pinarm.simulate(arm, smc, step, 1.0, sensor=pinarm.Sensor(delay=10**9))",
        "MAX_DELAY",
    )
    cases["space_n_1e9"] = (
        "from pinarm.sweep import Space, Uniform\n"
        "Space({'payload': Uniform(0.0, 1.0)}, n=10**9, seed=0)",
        "MAX_ROLLOUTS",
    )
    cases["grids_crossed_1e15"] = (
        "import numpy as np\nfrom pinarm.sweep import Grid, Space\n"
        "g = Grid(np.arange(1e5))\nSpace({'payload': g, 'mass_scale': g, 'k': g})",
        "MAX_ROLLOUTS",
    )
    return cases


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    Path(MARKER).unlink(missing_ok=True)
    cases = _cases(tmp_path_factory.mktemp("hostile_untrusted"))
    results = run_cases({name: code for name, (code, _) in cases.items()}, timeout=30)
    return {name: (results[name], needle) for name, (_, needle) in cases.items()}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "case" in metafunc.fixturenames:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            metafunc.parametrize("case", sorted(_cases(Path(tmp))))


def test_case_ends_in_a_named_error_or_a_safe_load(outcomes: dict[str, Any], case: str) -> None:
    """No crash, hang, raw exception or command run; the message names the limit or the rule;
    refused within 10 s of CPU (the expansion's own time limit is 5 s)."""
    result, needle = outcomes[case]
    assert result["outcome"] in ("ok", "error"), result
    assert needle in (result.get("message") or result.get("result") or ""), result
    assert result["seconds"] is not None and result["seconds"] < 10.0, result
    if result["outcome"] == "error":
        assert "\n" not in result["message"], result
    assert not Path(MARKER).exists()
