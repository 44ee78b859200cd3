"""A sweep's rollouts watched: picked by rank, rerun with the sweep's numbers, a search's Pareto
front embedded and playable, a saved sweep viewed again by ``pinarm animate --batch``."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import pinarm
from pinarm import metrics
from pinarm.cli import main
from pinarm.sweep import Space, SweepResult, Uniform, sweep
from pinarm.sweep.record import notable, ranked
from viz_support import page_player

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])


def test_ranked_puts_finite_then_never_settled_then_failed() -> None:
    """Best to worst: finite values ascending, then +inf (never settled), then failed rollouts;
    notable takes the best, the median and the worst first."""
    columns = {
        "index": np.arange(6),
        "settling_time": np.array([2.0, np.inf, 1.0, np.nan, 3.0, np.inf]),
        "success": np.array([True, True, True, False, True, True]),
    }
    result = SweepResult(columns, (), ("settling_time", "success"))
    assert ranked(result, "settling_time").tolist() == [2, 0, 4, 1, 5, 3]
    assert notable(result, "settling_time", 3) == [2, 4, 3]
    assert notable(result, "settling_time", 6) == [2, 4, 3, 0, 1, 5]


def test_record_reruns_the_sweeps_own_rollouts() -> None:
    """The recorded rollouts are the sweep's: their reruns' settling times (step_info on the
    page's own trajectories) equal the table's, and the list shows the table's values."""
    arm = pinarm.load_arm(gravity=9.8)
    pid = pinarm.PID(kp=[159.0, 24.0], ki=[265.0, 40.0], kd=[31.8, 4.8])
    space = Space({"payload": Uniform(0.0, 1.0, step=0.25)}, n=6, seed=1)
    result = sweep(arm, pid, pinarm.Step(PICK, initial=REST), 3.0, q0=REST, space=space)
    from pinarm.sweep.record import group_of

    chosen = notable(result, n=4)
    group = group_of(result, chosen, "PID", (1.0, 0.0, 0.0))
    assert [r.index for r in group.rollouts] == chosen
    for r, row in zip(group.rollouts, group.rows or [], strict=True):
        infos = [metrics.step_info(r.t, r.q[:, j], REST[j], PICK[j]) for j in range(2)]
        ts = [np.inf if np.isnan(i.settling_time) else i.settling_time for i in infos]  # type: ignore[union-attr]
        assert result.row(r.index)["settling_time"] == pytest.approx(max(ts), abs=1e-12)
        assert row["settling time [s]"] == result.row(r.index)["settling_time"]
        assert row["payload"] == result.row(r.index)["payload"]
    page = result.record(n=3).html()
    assert page_player(page)["ghosts"]["list"][0]["rollout"] == chosen[0]


SEARCH = """
[task]
reference = "step"
start = [-1.5708, 0.0]
target = [-0.6, 1.2]
duration = 1.0
[controllers]
kinds = ["smc"]
[search]
population = 6
generations = 2
seed = 0
[search.smc]
bounds = { lam = [2.0, 20.0], k = [5.0, 100.0] }
objective = "settling_time"
"""


def _data(page: str) -> dict[str, object]:
    raw = re.search(r'id="pinarm-sweep-data">(.*?)</script>', page, flags=re.S)
    assert raw is not None
    return dict(json.loads(raw.group(1)))


def test_a_gain_search_embeds_its_pareto_front(tmp_path: Path) -> None:
    """A search's page draws its Pareto front of settling time against peak torque: exactly the
    rollouts no other rollout beats on both (checked pair by pair), each embedded (playable)."""
    config = tmp_path / "search.toml"
    config.write_text(SEARCH, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", "--config", str(config), "--out", str(out), "--threads", "1"]) == 0
    import pandas as pd

    table = pd.read_parquet(out / "results.parquet")
    data = _data((out / "sweep.html").read_text(encoding="utf-8"))
    front = next(f for f in data["fronts"] if f["y"] == "peak_torque")  # type: ignore[attr-defined]
    xy = table[["settling_time", "peak_torque"]].to_numpy(dtype=float)
    finite = np.isfinite(xy).all(axis=1)
    on_front = [
        int(i)
        for i in np.flatnonzero(finite)
        if not any((xy[k] <= xy[i]).all() and (xy[k] < xy[i]).any() for k in np.flatnonzero(finite))
    ]
    assert sorted(front["rollouts"]) == sorted(table.index[on_front].tolist())
    embedded = {tuple(e) for e in data["embedded"]}  # type: ignore[attr-defined]
    assert {(0, r) for r in front["rollouts"][:8]} <= embedded


def test_animate_batch_views_a_saved_sweep(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``pinarm animate --batch DIR`` reruns the folder's best, median and worst rollouts of
    each controller (or ``--rollouts``) into one page; a folder that is not a sweep's is one
    line."""
    config = tmp_path / "sweep.toml"
    config.write_text(SEARCH.split("[search]")[0] + "[space.params]\npayload = [0.0, 0.5, 1.0]\n")
    out = tmp_path / "out"
    assert main(["sweep", "--config", str(config), "--out", str(out), "--record", "0"]) == 0
    assert 'id="sweep-view"' not in (out / "sweep.html").read_text(encoding="utf-8")
    page = tmp_path / "rollouts.html"
    assert main(["animate", "--batch", str(out), "--out", str(page)]) == 0
    assert "3 rollouts of SMC" in capsys.readouterr().out
    ghosts = page_player(page.read_text(encoding="utf-8"))["ghosts"]["list"]
    assert sorted(g["rollout"] for g in ghosts) == [0, 1, 2]
    assert main(["animate", "--batch", str(out), "--rollouts", "2", "--out", str(page)]) == 0
    assert [g["rollout"] for g in page_player(page.read_text("utf-8"))["ghosts"]["list"]] == [2]
    capsys.readouterr()
    assert main(["animate", "--batch", str(tmp_path), "--out", str(page)]) == 2
    err = capsys.readouterr().err.strip()
    assert "has no config.toml" in err and "\n" not in err
    assert main(["animate", "--rollouts", "1", "--out", str(page)]) == 2
    assert "--rollouts: applies to --batch" in capsys.readouterr().err
