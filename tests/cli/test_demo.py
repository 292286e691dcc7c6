"""Tests of rbctrl.cli.demo: the whole case study writes an offline report folder."""

from __future__ import annotations

import json
import re

import pytest


@pytest.mark.slow
def test_quick_demo_writes_everything(quick_demo):
    """`rbctrl demo --quick` writes the report, animation, design, results and figures."""
    out, status = quick_demo
    assert status == 0
    for name in ("report.html", "animation.html", "design.json", "results.json"):
        assert (out / name).stat().st_size > 1000
    assert len(list((out / "figures").glob("*.png"))) == 5
    report = (out / "report.html").read_text()
    assert not re.search(r"""(src|href)=["']https?://""", report)
    assert "Tables 2–4" in report and "certified" in report
    assert "PoleRegion(" not in report and "Weights(" not in report and "rms_error" not in report
    assert report.count("data:image/png;base64,") == 5


@pytest.mark.slow
def test_quick_demo_certifies_and_reports_claims(quick_demo):
    """The quick demo's design is certified and every claim carries its per-joint ratios,
    the worst of which is the claim's ratio."""
    out, _ = quick_demo
    design = json.loads((out / "design.json").read_text())
    ver = design["verification"]
    assert ver["fresh_stable_fraction"] == 1.0 and ver["fresh_within_gamma_fraction"] >= 0.99
    assert max(ver["vertex_hinf_norms"]) <= design["controller"]["gamma"] * (1 + 1e-4)
    results = json.loads((out / "results.json").read_text())
    claims = results["claims"]
    assert set(claims) == {"circle_tracking", "disturbance_rejection", "mass_dispersion"}
    for c in claims.values():
        if c["verdict"] == "not judged":  # the paper's PD leaves its range (issue 20)
            assert c["pd_left_range"] and c["ratio_per_joint"] is None
            continue
        per = [p / h for p, h in zip(c["pd_per_joint"], c["hinf_per_joint"])]
        assert c["ratio_per_joint"] == pytest.approx(per)
        assert c["ratio"] == pytest.approx(min(per))


def test_tables_sentence_is_computed_from_the_bounds():
    """The Tables 2-3 sentence states the ratios of the bounds it is given, not fixed text."""
    from rbctrl.cli.demo import tables_departure
    from rbctrl.control.paper import TABLE2, TABLE3

    def scaled(t, k):
        mid = (t["max"] + t["min"]) / 2
        return {"min": mid + k * (t["min"] - mid), "max": mid + k * (t["max"] - mid)}

    same = tables_departure({"eta": TABLE2, "lambda": TABLE3})
    assert "spreads 1x as wide" in same and "is 0 orders" in same
    wide = tables_departure({"eta": scaled(TABLE2, 3.0), "lambda": scaled(TABLE3, 1e3)})
    assert "spreads 3x as wide" in wide and "is 3 orders" in wide


@pytest.mark.parametrize("verdict", ["holds", "fails"])
def test_demo_ends_with_the_claims_table_simulate_prints(tmp_path, capsys, monkeypatch, verdict):
    """`rbctrl demo` ends with the table `rbctrl simulate` prints for the same results.json
    (headline metrics, then every claim's verdict), then the report's path."""
    import rbctrl.cli.demo as demo
    from rbctrl.cli.main import main
    from rbctrl.core.io import write_json
    from rbctrl.experiments.summary import outcome, summary_table

    claim = {"claim": "x", "verdict": verdict, "hinf_diverged": False, "ratio": 1.5,
             "worse_joints": [] if verdict == "holds" else ["joint1"]}  # fmt: skip
    results = {
        "experiments": {"step": {"hinf": {"settling_time_s": 0.4, "diverged": False}}},
        "claims": {"circle_tracking": claim},
        "outcome": outcome([], {"circle_tracking": claim}),
    }

    def fake_run_demo(*, out, **_):
        write_json(out / "results.json", results)
        return out

    monkeypatch.setattr(demo, "run_demo", fake_run_demo)
    out = tmp_path / "demo"
    assert main(["demo", "--quick", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed == summary_table(results) + f"\nreport: {out / 'report.html'}\n"
    assert verdict.upper() in printed and "circle_tracking" in printed


def test_the_written_design_is_the_file_and_its_check_is_load_design(rr_design):
    """The demo simulates the gains its design.json holds (as load_design reads them), and
    the check it runs in a worker accepts that file and refuses it once a claim is edited,
    with load_design's own line."""
    import numpy as np

    from rbctrl.cli.demo import _written_design, verify_design_file
    from rbctrl.errors import DesignFileError
    from rbctrl.files.design_file import load_design

    run, path = rr_design
    loaded = load_design(path)
    written = _written_design(path, run.robot)
    assert list(written.gains) == list(loaded.gains)
    for name, K in loaded.gains.items():
        assert np.array_equal(written.gains[name], K)
    assert written.data == loaded.data and written.path == loaded.path
    assert verify_design_file(str(path), []) is None
    data = json.loads(path.read_text())
    data["controller"]["gamma"] *= 0.5  # below the worst vertex norm
    bad = path.parent / "edited.json"  # beside it: the same relative robot paths
    bad.write_text(json.dumps(data))
    with pytest.raises(DesignFileError, match="gamma") as exc:
        load_design(bad)
    assert verify_design_file(str(bad), []) == exc.value.message
    bad.unlink()


def test_stage_clock_splits_the_run_into_its_laps():
    """Each lap holds the wall and CPU time since the previous one: a stage that spins the
    CPU 0.05 s records at least that much of both, and the laps come in their order."""
    import time

    from rbctrl.cli.demo import StageClock

    clock = StageClock()
    t = time.process_time()
    while time.process_time() - t < 0.05:
        pass
    clock.lap("busy")
    clock.lap("idle")
    assert list(clock.stages) == ["busy", "idle"]
    busy, idle = clock.stages["busy"], clock.stages["idle"]
    assert busy["cpu_s"] >= 0.05 and busy["wall_s"] >= busy["cpu_s"] * 0.999
    assert idle["cpu_s"] < 0.05 and idle["wall_s"] < busy["wall_s"]
