"""`pinarm compare` and pinarm.study end to end: outputs, metrics.json, reproducibility, physics."""

from __future__ import annotations

import json
import re

import numpy as np

from pinarm.cli import main
from pinarm.study import ANIMATIONS, FIGURES, OUTPUTS, build_tables, load_config, table2


def _no_nan(token: str) -> float:
    raise ValueError(f"metrics.json holds the non-JSON token {token}")


def test_compare_writes_every_output(short_run):
    """A run writes report.md, report.html, metrics.json, config.toml and one PNG per figure."""
    _, out = short_run
    for name in (*OUTPUTS, *(f[0] for f in FIGURES)):
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name
    assert (out / "fig2_uncompensated.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_metrics_json_is_valid_with_table2(short_run):
    """metrics.json is strict JSON (no NaN) and holds table2 for pid, smc and paper, with units."""
    results, out = short_run
    doc = json.loads((out / "metrics.json").read_text(), parse_constant=_no_nan)
    t2 = doc["table2"]
    assert set(t2) == {"pid", "smc", "paper"}
    for row in (t2["pid"], t2["smc"], t2["paper"]["pid"], t2["paper"]["smc"]):
        assert set(row) == {"settling_time", "overshoot"}
        assert all(len(row[k]) == 2 for k in row)
    assert t2["paper"] == {  # the paper's Table 2
        "pid": {"settling_time": [5.0, 7.0], "overshoot": [71.0, 44.0]},
        "smc": {"settling_time": [0.58, 0.69], "overshoot": [0.0, 0.0]},
    }
    assert doc["units"]["table2"] == {"settling_time": "s", "overshoot": "%"}
    np.testing.assert_allclose(
        t2["smc"]["settling_time"], results.regulation.steps["smc"][0].settling_time
    )
    for table in doc["tables"].values():
        assert all("unit" in column for column in table["columns"])


def test_report_html_is_self_contained(short_run):
    """report.html embeds every figure as a data URI, loads nothing from elsewhere, and links
    only to the animation pages next to it."""
    _, out = short_run
    text = (out / "report.html").read_text()
    sources = re.findall(r'src="([^"]*)"', text)
    assert len(sources) == len(FIGURES)
    assert all(s.startswith("data:image/png;base64,") for s in sources)
    assert set(re.findall(r'href="([^"]*)"', text)) <= set(ANIMATIONS)
    assert text.count("href=") == len(re.findall(r'href="animation_[A-Z]_\w+\.html"', text))
    md = (out / "report.md").read_text()
    assert all(f"]({f[0]})" in md for f in FIGURES)


def test_config_toml_reproduces_table2(short_run, tmp_path):
    """`pinarm compare --config out/config.toml` gives the same table2 (the run is deterministic)."""
    _, out = short_run
    assert main(["compare", "--config", str(out / "config.toml"), "--out", str(tmp_path)]) == 0
    first = json.loads((out / "metrics.json").read_text())
    again = json.loads((tmp_path / "metrics.json").read_text())
    assert again["table2"] == first["table2"]
    assert again == first
    assert load_config(tmp_path / "config.toml") == load_config(out / "config.toml")


def test_uncompensated_arm_conserves_energy(short_run):
    """With zero torque the total energy stays within 1e-6 of the energy exchanged."""
    results, _ = short_run
    a = results.uncompensated
    assert a.exchanged > 1.0
    assert a.drift < 1e-6 * a.exchanged


def test_boundary_layer_removes_chattering(short_run):
    """sat and tanh switching chatter less than sign: lower torque variation and HF share."""
    results, _ = short_run
    d = results.chattering
    for smooth in ("sat", "tanh"):
        assert np.all(d.variation[smooth] < 0.1 * d.variation["sign"])
        assert np.all(d.hf_share[smooth] < d.hf_share["sign"])


def test_smc_with_exact_model_follows_ideal_sliding(short_run):
    """With the exact model, the SMC's settling time in B matches its ideal sliding dynamics
    (ṡ = −K sat(s/Φ), ė = s − Λe) to within 5 % (the controller is sampled at 1 ms)."""
    results, _ = short_run
    measured = results.regulation.steps["smc"][0].settling_time
    np.testing.assert_allclose(measured, results.predicted["smc"].settling_time, rtol=0.05)


def test_full_default_run_smc_settles_before_pid(tmp_path, capsys):
    """The default study (as `make demo` runs it, but --no-animations): in B the SMC settles
    before the PID on both joints and both moves, without overshoot, and the run reports Table 2
    on stdout."""
    assert main(["compare", "--no-animations", "--out", str(tmp_path)]) == 0
    stdout = capsys.readouterr().out
    assert "Table 2" in stdout and "animation" not in stdout
    assert (
        not list(tmp_path.glob("animation*"))
        and "href=" not in (tmp_path / "report.html").read_text()
    )
    doc = json.loads((tmp_path / "metrics.json").read_text(), parse_constant=_no_nan)
    t2 = doc["table2"]
    never = float("inf")
    pid = [never if x is None else x for x in t2["pid"]["settling_time"]]
    assert all(x is not None for x in t2["smc"]["settling_time"])
    assert all(s < p for s, p in zip(t2["smc"]["settling_time"], pid, strict=True))
    assert all(x < 0.5 for x in t2["smc"]["overshoot"])
    rows = {row["name"]: row for row in doc["tables"]["regulation"]["rows"]}
    for move in ("rest → pick", "pick → place"):
        smc, pid_row = rows[f"SMC (sat), {move}"], rows[f"PID, {move}"]
        for j in (1, 2):
            assert smc[f"settling_time_{j}"] < (pid_row[f"settling_time_{j}"] or never)


def test_table2_helper_matches_metrics(short_run):
    """study.table2 is the first move of B, in seconds and percent."""
    results, _ = short_run
    t2 = table2(results)
    np.testing.assert_allclose(t2["pid"]["overshoot"], results.regulation.steps["pid"][0].overshoot)


def test_report_states_the_gains_used(short_run):
    """The gains table's 'used' columns are the gains the runs used (here all the rules', as
    the short config sets none), and the report says that no gain was set by hand."""
    results, out = short_run
    rows = {row[0]: row[2:] for row in build_tables(results)["gains"].rows}
    assert results.gains.set_by_config == ()
    assert rows["PID Kp"][:2] == results.gains.pid["kp"] == results.design.pid["kp"]
    assert rows["SMC K"][:2] == results.gains.smc["k"] == rows["SMC K"][2:]
    assert "`config.toml` sets none" in (out / "report.md").read_text()
    assert "# kp = [" in (out / "config.toml").read_text()  # derived, not pinned
