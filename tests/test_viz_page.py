"""The page's payload and panel, its size, and its display in Jupyter (no browser needed)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import umsgpack

import pinarm
import pinarm.viz as viz
from pinarm.style import CONTROLLER_COLORS
from pinarm.viz.packing import pack, unpack
from pinarm.viz.panel import BUCKETS
from viz_support import by_type, page_payload, page_player, recorded_commands, transform


@pytest.fixture(scope="module")
def arm() -> pinarm.Arm:
    return pinarm.load_arm(gravity=9.8)


def _pairs(a: object, b: object, path: str = "") -> list[tuple[str, object, object]]:
    """Every leaf of two decoded commands side by side (they must have the same structure)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), path
        return [p for k in a for p in _pairs(a[k], b[k], f"{path}/{k}")]
    if isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        return [p for i, (x, y) in enumerate(zip(a, b, strict=True)) for p in _pairs(x, y, path)]
    return [(path, a, b)]


def test_payload_round_trip_is_exact_but_for_float32_and_the_stated_vertex_bound() -> None:
    """UR5's page decodes to its recording's commands: strings, integers and indices exactly,
    track values to float32 (what three.js keeps), mesh vertices within extent / 131 070."""
    ur5 = pinarm.load_arm("ur5")
    t = np.linspace(0, 1, 11)
    rec = viz.record(ur5, t, 0.3 * np.sin(np.outer(t, np.arange(1, 7))))
    original = [umsgpack.unpackb(c.data) for c in rec.commands]
    decoded, extra = unpack(pack(rec.commands, {"x": [1, "two"]}))
    assert extra == {"x": [1, "two"]}
    assert len(decoded) == len(original)
    worst = 0.0
    for a, b in zip(original, decoded, strict=True):
        for path, x, y in _pairs(a, b):
            if isinstance(x, umsgpack.Ext):
                assert isinstance(y, umsgpack.Ext) and x.type == y.type, path
                if x.type != 0x17:  # integers: exact
                    assert x.data == y.data, path
                    continue
                u, v = np.frombuffer(x.data, "<f4"), np.frombuffer(y.data, "<f4")
                if path.endswith("attributes/position/array") and "geometries" in path:
                    box = u.reshape(-1, 3)
                    bound = np.ptp(box, axis=0) / 131070 + 1e-7
                    err = np.abs(box - v.reshape(-1, 3))
                    assert (err <= bound).all(), path
                    worst = max(worst, float(err.max()))
                else:
                    assert np.array_equal(u, v), path
            elif isinstance(x, float):
                track = "/keys/value" in path
                assert y == (float(np.float32(x)) if track else x), path
            elif path.endswith("/time"):
                assert float(x) == y, path
            else:
                assert x == y, path
    assert 0 < worst < 5e-6  # [m]: UR5's largest link is 0.5 m long


def test_panel_shows_errors_torques_and_s_in_the_studys_colors(arm: pinarm.Arm) -> None:
    """A comparison's panel: e, τ and s (for the SMC only), one line per run and joint in the
    run's color; a long line keeps each bucket's extremes; values within 5e-5 of the largest."""
    pid = pinarm.simulate(arm, pinarm.PID(kp=200.0, ki=0.0, kd=30.0), pinarm.Step([0.5, -0.3]), 2.0)
    smc_law = pinarm.SlidingMode(arm, lam=5.0, k=10.0, phi=0.05)
    smc = pinarm.simulate(arm, smc_law, pinarm.Step([0.5, -0.3]), 2.0)
    colors = [CONTROLLER_COLORS["pid"], CONTROLLER_COLORS["smc"]]
    rec = viz.record_comparison([(arm, pid, "PID"), (arm, smc, "SMC")], colors=colors)
    panel = page_player(rec.html())["panel"]
    titles = [p["title"] for p in panel["plots"]]
    assert titles == ["joint error e", "torque \u03c4", "sliding variable s"]
    hexes = ["#d62728", "#1f77b4"]
    for plot, name in zip(panel["plots"], ("e", "tau", "s"), strict=True):
        runs = [(0, pid), (1, smc)] if name != "s" else [(1, smc)]
        assert [(line["run"], line["color"]) for line in plot["lines"]] == [
            (i, hexes[i]) for i, _ in runs for _ in range(2)
        ]
        for line, (i, result) in zip(plot["lines"][::2], runs, strict=True):
            y = np.asarray(getattr(result, name))[:, 0]
            got = np.asarray(line["y"])
            assert len(got) == len(panel["times"][i]) == 2 * BUCKETS < len(y)
            tol = 5e-5 * np.abs(y).max() + 1e-12
            assert got.max() == pytest.approx(y.max(), abs=tol)
            assert got.min() == pytest.approx(y.min(), abs=tol)
    assert [k["dash"] for k in panel["key"]] == [[], [6, 3]]


def test_bare_arrays_plot_the_joint_positions(arm: pinarm.Arm) -> None:
    """Recorded from t and q only, the panel plots q; a result without signals gets none."""
    t = np.linspace(0, 1, 21)
    q = np.stack([np.sin(t), t], axis=1)
    panel = viz.record(arm, t, q).panel
    assert panel is not None and [p["title"] for p in panel["plots"]] == ["joint position q"]
    np.testing.assert_allclose(panel["plots"][0]["lines"][1]["y"], t, atol=1e-4)
    bare = SimpleNamespace(t=t, q=q)
    assert [p["title"] for p in viz.record(arm, bare).panel["plots"]] == ["joint position q"]


def test_page_sizes_meet_the_targets(arm: pinarm.Arm) -> None:
    """A 10 s run of the paper's arm at 30 fps ≤ 0.9 MB, one UR5 run ≤ 1.5 MB."""
    smc = pinarm.SlidingMode(arm, lam=5.0, k=10.0, phi=0.05)
    result = pinarm.simulate(arm, smc, pinarm.Step([0.5, -0.3]), 10.0)
    assert len(viz.record(arm, result).html().encode()) <= 900_000
    ur5 = pinarm.load_arm("ur5")
    t = np.linspace(0, 10, 1001)
    page = viz.record(ur5, t, 0.3 * np.sin(np.outer(t, np.arange(1, 7)))).html()
    assert len(page.encode()) <= 1_500_000
    assert len(page_payload(page)) < 0.75 * len(page)


def test_jupyter_gets_the_page_once_and_one_line_of_text(
    arm: pinarm.Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """IPython's formatter (what every front end receives) gets the page once, in the iframe's
    srcdoc, and a one-line text/plain; show() displays the same bundle."""
    from IPython.core.formatters import DisplayFormatter

    rec = viz.record(arm, [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]], title="one")
    data, _ = DisplayFormatter().format(rec)
    assert set(data) == {"text/html", "text/plain"}
    marker = page_payload(rec.html())[:200]
    assert sum(value.count(marker) for value in data.values()) == 1
    assert data["text/html"].startswith("<iframe srcdoc=")
    assert "\n" not in data["text/plain"] and len(data["text/plain"]) < 200
    shown: list[object] = []
    monkeypatch.setattr("IPython.display.display", shown.append)
    monkeypatch.setattr("pinarm.viz.jupyter.in_kernel", lambda: True)
    viz.show(rec)
    (obj,) = shown
    shown_data, _ = DisplayFormatter().format(obj)
    assert set(shown_data) == {"text/html", "text/plain"}
    assert sum(value.count(marker) for value in shown_data.values()) == 1


def _ndc(point: np.ndarray, eye: np.ndarray, aspect: float) -> np.ndarray:
    """A point's normalised device coordinates for a camera at ``eye`` (three.js coordinates,
    y up) looking at the origin with meshcat's 45° vertical field of view."""
    forward = -eye / np.linalg.norm(eye)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = point - eye
    tan = np.tan(np.deg2rad(45.0) / 2)
    return np.array([d @ right / (d @ forward) / (tan * aspect), d @ up / (d @ forward) / tan])


@pytest.mark.parametrize("robot", ["two_link", "ur5"])
def test_camera_frames_every_arm_of_a_comparison(robot: str) -> None:
    """Every joint and end-effector position of both runs, at every 10th frame, projects inside
    the 3-D view (aspect 1.2 beside the panel), by forward kinematics and the recorded camera."""
    import pinocchio as pin

    arm = pinarm.load_arm(robot if robot != "two_link" else None)
    t = np.linspace(0, 2, 41)
    waves = [0.6 * np.sin(np.outer(t, np.arange(1, arm.nq + 1)) + k) for k in (0.0, 1.0)]
    runs = [(arm, SimpleNamespace(t=t, q=q), f"run {k}") for k, q in enumerate(waves)]
    rec = viz.record_comparison(runs)
    cmds = recorded_commands(rec)
    (cam,) = [c for c in by_type(cmds, "set_property") if c["property"] == "position"]
    eye = np.array(cam["value"])
    root = transform(cmds, "/meshcat")
    data = arm.model.createData()
    for k, q in enumerate(waves):
        base = root @ transform(cmds, f"/meshcat/run{k}")
        for qi in q[::10]:
            pin.forwardKinematics(arm.model, data, qi)
            points = [m.translation for m in data.oMi] + [arm.end_effector_position(qi)]
            for p in points:
                x, y, z = (base @ np.r_[p, 1.0])[:3]
                u, v = _ndc(np.array([x, z, -y]), eye, 1.2)
                assert abs(u) < 1 and abs(v) < 1, (k, p)


def test_floor_grid_lies_in_front_of_the_camera_and_tints_reach_the_parts() -> None:
    """UR5: the floor grid's half-width (meshcat's 10 m, scaled) is within the camera's distance;
    in a comparison each Collada part is 80 % the run's tint and 20 % the file's color."""
    ur5 = pinarm.load_arm("ur5")
    t = np.linspace(0, 1, 11)
    q = 0.3 * np.sin(np.outer(t, np.arange(1, 7)))
    tint = (1.0, 0.0, 0.0)
    rec = viz.record_comparison([(ur5, SimpleNamespace(t=t, q=q), "a")], colors=[tint])
    cmds = recorded_commands(rec)
    (cam,) = [c for c in by_type(cmds, "set_property") if c["property"] == "position"]
    scale = np.linalg.norm(transform(cmds, "/Grid")[:3, 0])
    assert 10.0 * scale <= 0.8 * np.linalg.norm(cam["value"])
    base = viz.record(ur5, t, q)  # the same parts in the file's colors
    plain = {
        c["path"]: c["object"]["materials"][0]["color"]
        for c in recorded_commands(base)
        if "/geometry/material" in c["path"]
    }
    tinted = {
        c["path"]: c["object"]["materials"][0]["color"]
        for c in cmds
        if "/geometry/material" in c["path"]
    }
    assert set(plain) == set(tinted) and len(plain) >= 7
    for path, color in plain.items():
        rgb = np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255]) / 255
        want = 0.2 * rgb + 0.8 * np.array(tint)
        got = tinted[path]
        got_rgb = np.array([(got >> 16) & 255, (got >> 8) & 255, got & 255]) / 255
        np.testing.assert_allclose(got_rgb, want, atol=1.5 / 255)
