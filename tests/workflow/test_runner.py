"""Tests of rbctrl.workflow.runner: results.json, figures, reproducibility and the animation."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rbctrl.errors import DesignFileError, SimulationError
from rbctrl.workflow.design import run_design
from rbctrl.workflow.pipeline import run_uncertainty
from rbctrl.workflow.runner import run_animate, run_simulate


@pytest.fixture(scope="module")
def design_path(tmp_path_factory):
    unc = run_uncertainty("rr_planar", n_parameters=100, n_states=40, seed=0)
    path = tmp_path_factory.mktemp("runner") / "design.json"
    run_design(unc.robot, unc=unc, out=path)
    return path


@pytest.fixture(scope="module")
def sim_dir(design_path):
    out = design_path.parent / "sim"
    run_simulate(design_path, experiment="all", quick=True, plants=3, seed=1, out=out)
    return out


def test_results_json_has_the_metrics(sim_dir):
    """results.json holds per-joint errors, settling, peak torque for every experiment."""
    res = json.loads((sim_dir / "results.json").read_text())
    exps = res["experiments"]
    assert set(exps) == {"step", "circle", "disturbance", "monte_carlo"}
    for body in exps.values():
        for ctrl in ("hinf", "pd", "paper"):
            m = body[ctrl]
            assert len(m["rms_error"]) == 2 and len(m["max_error"]) == 2
            assert "settling_time" in m or "settling_time_max_s" in m
            assert m["peak_torque"] > 0
    assert exps["circle"]["hinf"]["workspace_rms_error"] > 0
    assert exps["monte_carlo"]["pd"]["dispersion"] >= 0
    assert set(res["claims"]) == {"circle_tracking", "disturbance_rejection", "mass_dispersion"}
    for fig in ("step", "circle", "disturbance_error", "disturbance_torque", "monte_carlo"):
        assert (sim_dir / "figures" / f"{fig}.png").stat().st_size > 10_000


def test_hinf_beats_pd_on_the_step(sim_dir):
    """The certified H∞ gain settles the paper's step faster than the PD baseline."""
    res = json.loads((sim_dir / "results.json").read_text())
    step = res["experiments"]["step"]
    assert max(step["hinf"]["rms_error"]) < max(step["pd"]["rms_error"])


def test_same_seed_same_results(design_path, tmp_path):
    """Two runs with the same seed write identical results.json files."""
    a, b = tmp_path / "a", tmp_path / "b"
    for out in (a, b):
        run_simulate(design_path, experiment="circle", quick=True, seed=5, out=out)
    ra = json.loads((a / "results.json").read_text())
    rb = json.loads((b / "results.json").read_text())
    ra.pop("design"), rb.pop("design")
    assert ra == rb


def test_bad_requests(design_path, tmp_path):
    """Unknown experiments, too few plants and missing files raise clear errors."""
    with pytest.raises(SimulationError, match="unknown experiment"):
        run_simulate(design_path, experiment="jump")
    with pytest.raises(SimulationError, match="plants"):
        run_simulate(design_path, experiment="montecarlo", plants=1)
    with pytest.raises(DesignFileError):
        run_animate(tmp_path, tmp_path / "a.html")


def test_animation_from_results(sim_dir):
    """The circle is replayed (design found via results.json) into ≤ 3 MB of offline HTML."""
    out = sim_dir / "animation.html"
    info = run_animate(sim_dir, out)
    html = out.read_text()
    assert info.size_bytes == out.stat().st_size <= 3_000_000
    assert info.n_frames > 10
    assert '<script src="http' not in html and 'href="http' not in html
    data = np.load(sim_dir / "trajectories.npz")
    assert data["circle/hinf/q"].shape[1] == 2
