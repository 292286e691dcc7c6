"""Tests of rbctrl.demo: the whole case study writes an offline report folder."""

from __future__ import annotations

import json
import re

import pytest

from rbctrl.cli import main


@pytest.mark.slow
def test_quick_demo_writes_everything(tmp_path, capsys):
    """`rbctrl demo --quick` writes the report, animation, design, results and figures."""
    out = tmp_path / "out"
    assert main(["demo", "--quick", "--out", str(out)]) == 0
    for name in ("report.html", "animation.html", "design.json", "results.json"):
        assert (out / name).stat().st_size > 1000
    assert len(list((out / "figures").glob("*.png"))) == 5
    report = (out / "report.html").read_text()
    assert not re.search(r"""(src|href)=["']https?://""", report)
    assert "Tables 2-4" in report and "certified" in report
    design = json.loads((out / "design.json").read_text())
    assert design["verification"]["fresh_stable_fraction"] == 1.0
    results = json.loads((out / "results.json").read_text())
    assert set(results["claims"]) == {"circle_tracking", "disturbance_rejection", "mass_dispersion"}
    assert "report:" in capsys.readouterr().out
