"""Hostile URDFs, each loaded in a child process with a memory limit and a timeout: every one
loads correctly or raises a PinarmError within a second, and none crashes, hangs or raises raw."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
from corpus import chain, tool_arm
from sandbox import run_cases

import pinarm
from pinarm.arm import guard

FAST = 1.0
"""[s] the longest a refusal may take (the issue: within 1 s for what can be checked up front)."""


def _files(folder: Path) -> dict[str, tuple[str, str, str]]:
    """Case name -> (code to run, expected outcome, a text the message or result must hold)."""
    files = {
        # deep chains: 5,000 links (one joint moving) killed every command in 0.4 s (exit 139)
        "chain_5000_fixed": (chain(5000, movable=1), "error", "max_links"),
        "chain_999_moving": (chain(1000), "error", "max_nv"),
        "chain_over_max_nv": (chain(guard.limits.max_nv + 2), "error", "max_nv"),
        "chain_1000_fixed": (chain(1000, movable=1), "ok", "nv=1"),
        "chain_100_moving": (chain(101), "ok", "nv=100"),
        # huge and overflowing numbers
        "mass_1e308": (tool_arm(tool_mass="1e308"), "error", ""),
        "origin_1e308": (tool_arm(origin="1e308 0 0"), "error", ""),
        "mass_400_digits": (tool_arm(tool_mass="1" + "0" * 400), "error", ""),
        # hostile names: markup, quotes, control characters, non-ASCII, very long
        "name_markup": (tool_arm(tool="&lt;script&gt;alert(1)&lt;/script&gt;"), "ok", ""),
        "name_quotes": (tool_arm(tool="a&quot;b&apos;c"), "ok", ""),
        "name_unicode": (tool_arm(tool="outil-é-工具-🦾"), "ok", ""),
        "name_newline": (tool_arm(tool="a&#10;b"), "ok", ""),
        "name_long": (tool_arm(tool="t" * 100_000), "ok", ""),
        "name_1e6_missing": (  # the refusal's message was 2 MB: names are cut
            tool_arm(tool="t" * 10**6).replace('child link="t', 'child link="u'),
            "error",
            "…",
        ),
        "root_joint_name": (tool_arm(tool_joint="root_joint"), "ok", ""),
        "mesh_name_300_bytes": (
            tool_arm().replace(
                '<link name="link1">',
                f'<link name="link1"><visual><geometry><mesh filename="{"m" * 300}.stl"/>'
                "</geometry></visual>",
            ),
            "ok",
            "",
        ),
    }
    cases = {}
    for name, (text, outcome, needle) in files.items():
        path = folder / f"{name}.urdf"
        path.write_text(text, encoding="utf-8")
        code = f"arm = pinarm.load_arm({str(path)!r}); result = f'{{arm!r}} M={{arm.total_mass}}'"
        cases[name] = (code, outcome, needle)
    for name in guard.RESERVED_NAMES:  # a test per reserved name, wherever it appears
        for where in ("base", "link", "joint", "tool", "tool_joint"):
            path = folder / f"reserved_{name}_{where}.urdf"
            path.write_text(tool_arm(**{where: name}), encoding="utf-8")
            code = f"pinarm.load_arm({str(path)!r})"
            cases[f"reserved_{name}_{where}"] = (code, "error", "reserved by Pinocchio")
    os.mkfifo(folder / "fifo.urdf")
    big = folder / "big.urdf"
    with big.open("wb") as fh:  # sparse: no disk used
        fh.truncate(guard.limits.max_file_bytes + 1)
    special = {
        "fifo": (f"pinarm.load_arm({str(folder / 'fifo.urdf')!r})", "error", "not a regular"),
        "device": ("pinarm.load_arm('/dev/zero')", "error", "not a regular"),
        "name_too_long": (f"pinarm.load_arm({'x' * 5000 + '.urdf'!r})", "error", "too long"),
        "name_nul": ("pinarm.load_arm('a\\x00b.urdf')", "error", "null"),
        "huge_file": (f"pinarm.load_arm({str(big)!r})", "error", "max_file_bytes"),
        "deep_raised_links": (
            "from pinarm.arm import guard\nguard.limits.max_links = 10**6\n"
            f"pinarm.load_arm({str(folder / 'chain_5000_fixed.urdf')!r})",
            "error",
            "max_depth",
        ),
    }
    cases.update(special)
    return cases


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("hostile_urdfs")
    cases = _files(folder)
    results = run_cases({name: code for name, (code, _, _) in cases.items()})
    return {name: (results[name], outcome, needle) for name, (_, outcome, needle) in cases.items()}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "case" in metafunc.fixturenames:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            names = sorted(_files(Path(tmp)))
        metafunc.parametrize("case", names)


def test_case_ends_in_a_result_or_a_named_error(outcomes: dict[str, Any], case: str) -> None:
    result, outcome, needle = outcomes[case]
    assert result["outcome"] in ("ok", "error"), result  # never a crash, hang or raw exception
    assert result["outcome"] == outcome, result
    text = result.get("message") or result.get("result") or ""
    assert needle in text, result
    if outcome == "error":
        assert result["seconds"] < FAST, result
        assert "\n" not in result["message"] and len(result["message"]) <= 2000


def test_reserved_name_check_off_the_audit_still_refuses(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without the name check, a fixed joint named 'universe' loses the 2 kg tool in Pinocchio;
    the audit after the build sees it (no silent model change)."""
    monkeypatch.setattr(guard, "RESERVED_NAMES", ())
    with pytest.raises(pinarm.URDFError, match=r"differs from the URDF.*carries 0.5 kg.*2.5 kg"):
        pinarm.arm.arm_from_document(pinarm.arm.parse_urdf(tool_arm(tool_joint="universe")))


def test_the_audit_passes_every_shipped_robot() -> None:
    """Total mass of every registry robot's model equals its URDF's (the audit ran on load)."""
    for name in pinarm.robot_names():
        arm = pinarm.load_arm(name)
        assert arm.total_mass == pytest.approx(sum(arm.link_masses.values()), rel=1e-9)


def test_limits_are_adjustable(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(guard.limits, "max_nv", 1)
    with pytest.raises(pinarm.URDFError, match=r"2 moving joints.*max_nv"):
        pinarm.load_arm()


def test_depth_walk_is_linear() -> None:
    """The tree walks are loops, not recursion, and linear: 20,000 links in well under a second
    each (the quadratic walk took 24 s on 10,000)."""
    import time

    parent_of = {f"l{i}": f"l{i - 1}" for i in range(1, 200_000)}
    start = time.perf_counter()
    assert guard.tree_depth(parent_of) == 199_999
    assert time.perf_counter() - start < 2.0
