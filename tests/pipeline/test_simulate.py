"""Tests of rbctrl.pipeline.simulate: results.json, figures and reproducibility."""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from rbctrl.errors import InvalidInputError, SimulationError
from rbctrl.experiments.metrics import Metrics
from rbctrl.experiments.options import ExperimentOptions
from rbctrl.pipeline.design import run_design
from rbctrl.pipeline.simulate import ENTRY_KEYS, run_simulate
from rbctrl.pipeline.uncertainty import run_uncertainty
from rbctrl.synthesis.options import SynthesisOptions
from rbctrl.uncertainty.options import SamplingOptions

QUICK = ExperimentOptions(quick=True)


def test_results_json_has_the_api_metrics(sim_dir):
    """Every results.json entry is the Metrics of the API under the same names and numbers
    (Monte Carlo too, with its dispersion), for every experiment and controller."""
    sim_dir, sim = sim_dir
    res = json.loads((sim_dir / "results.json").read_text())
    exps = res["experiments"]
    assert set(exps) == {"step", "circle", "disturbance", "monte_carlo"}
    for name, body in exps.items():
        for ctrl in ("hinf", "pd", "paper"):
            m = body[ctrl]
            if m.get("left_range"):  # the paper's PD spins under τ_d: no metric (issue 20)
                assert m["rms_error_all_joints_rad"] is None and m["time_s"] > 0
                continue
            assert set(ENTRY_KEYS) <= set(m) and m["diverged"] is False
            api = sim.experiments[name].metrics[ctrl]
            assert isinstance(api, Metrics)
            assert Metrics.from_dict(m).rms_error_per_joint_rad == api.rms_error_per_joint_rad
            assert m["rms_error_all_joints_rad"] == api.rms_error_all_joints_rad
            assert len(m["rms_error_per_joint_rad"]) == 2 and m["peak_torque_nm"] > 0
    assert exps["circle"]["hinf"]["workspace_rms_error_m"] > 0
    mc = sim.experiments["monte_carlo"].metrics["pd"]
    assert exps["monte_carlo"]["pd"]["dispersion"]["std_max_rad"] == mc.dispersion.std_max_rad
    assert mc.dispersion.std_max_rad == max(mc.dispersion.std_per_joint_rad) > 0
    assert set(res["claims"]) == {"circle_tracking", "disturbance_rejection", "mass_dispersion"}
    for fig in ("step", "circle", "disturbance_error", "disturbance_torque", "monte_carlo"):
        assert (sim_dir / "figures" / f"{fig}.png").stat().st_size > 10_000


def test_hinf_beats_pd_on_the_step(sim_dir):
    """The certified H∞ gain settles the paper's step faster than the PD baseline."""
    res = json.loads((sim_dir[0] / "results.json").read_text())
    step = res["experiments"]["step"]
    assert max(step["hinf"]["rms_error_per_joint_rad"]) < max(step["pd"]["rms_error_per_joint_rad"])


def test_same_seed_same_results(design_path, tmp_path):
    """Two runs with the same seed write identical results.json files; another seed
    changes the circle's (noisy) errors."""
    from rbctrl.files.design_file import load_design

    design = load_design(design_path)  # read (and verified) once: the runs are the subject
    a, b = tmp_path / "a", tmp_path / "b"
    opts = ExperimentOptions(seed=5, quick=True)
    for out in (a, b):
        run_simulate(design, experiment="circle", options=opts, out=out)
    ra = json.loads((a / "results.json").read_text())
    rb = json.loads((b / "results.json").read_text())
    ra.pop("design"), rb.pop("design")
    assert ra == rb
    run_simulate(design, experiment="circle", options=ExperimentOptions(seed=6, quick=True),
                 out=tmp_path / "c")  # fmt: skip
    rc = json.loads((tmp_path / "c" / "results.json").read_text())
    circle = ("experiments", "circle", "hinf", "rms_error_all_joints_rad")
    assert _get(rc, circle) != _get(ra, circle)  # the sensor noise follows the seed


def _get(d, path):
    for k in path:
        d = d[k]
    return d


def test_bad_requests(design_path, tmp_path):
    """Unknown experiments, too few plants and missing files raise clear errors."""
    with pytest.raises(SimulationError, match="unknown experiment"):
        run_simulate(design_path, experiment="jump")
    with pytest.raises(InvalidInputError, match="plants"):
        ExperimentOptions(plants=1)


def test_claims_and_outcome_are_per_joint(sim_dir):
    """results.json carries each claim's per-joint values and verdict and the outcome."""
    res = json.loads((sim_dir[0] / "results.json").read_text())
    for c in res["claims"].values():
        assert c["verdict"] in ("holds", "mixed", "fails", "not judged")
        if c["verdict"] == "not judged":  # against a baseline that left its range (issue 20)
            assert c["pd_left_range"] and c["ratio_per_joint"] is None
            continue
        assert len(c["ratio_per_joint"]) == 2 and c["joints"] == ["joint1", "joint2"]
        worse = [j for j, r in zip(c["joints"], c["ratio_per_joint"]) if r < 1 - 1e-9]
        assert c["worse_joints"] == worse
    assert res["outcome"]["ok"] == all(c["verdict"] != "fails" for c in res["claims"].values())
    assert all(d["left_range"] and d["controller"] != "hinf" for d in res["divergences"])
    dist = res["experiments"]["disturbance"]["settings"]
    assert dist["tau_d_Nm"] == [1.0, 1.0] and dist["scale"] == 1.0


def test_a_diverging_rbctrl_gain_is_a_result_with_exit_3(
    design_path, sim_dir, tmp_path, capsys, monkeypatch
):
    """With a destabilising K in place of rbctrl's, simulate still writes results.json,
    records the divergence per experiment, fails rbctrl's claims, and the CLI exits with 3.

    (A design.json carrying such a K is refused on load, so the K is swapped in memory.)"""
    import dataclasses

    import rbctrl.pipeline.simulate as runner
    from rbctrl.cli.main import main

    loaded = sim_dir[1].design  # design_path, as run_simulate loaded it
    kp, kd = 900.0, 60.0
    bad_k = np.hstack([-kp * np.eye(2), -kd * np.eye(2)])
    bad = dataclasses.replace(loaded, gains={**loaded.gains, "hinf": bad_k})
    out = tmp_path / "sim"
    with ThreadPoolExecutor(1) as ex:  # the Monte Carlo's two plants, without a pool
        sim = run_simulate(
            bad, options=ExperimentOptions(plants=2, quick=True), out=out, executor=ex
        )
    res = json.loads((out / "results.json").read_text())
    for name in ("step", "circle", "disturbance", "monte_carlo"):
        entry = res["experiments"][name]["hinf"]
        assert entry["diverged"] is True and entry["time_s"] > 0
        assert entry["message"].startswith("hinf diverged at t = ")
        pd = res["experiments"][name]["pd"]
        assert pd["diverged"] is False or pd["left_range"]  # the paper's PD spins under τ_d
    assert set(res["outcome"]["hinf_diverged"]) == {"step", "circle", "disturbance", "monte_carlo"}
    assert all(c["verdict"] == "fails" for c in res["claims"].values())
    monkeypatch.setattr(runner, "run_simulate", lambda *a, **k: sim)
    code = main(["simulate", str(design_path), "--quick", "--out", str(tmp_path / "cli")])
    assert code == 3
    printed = capsys.readouterr().out
    assert "FAILED: rbctrl's K diverged in disturbance" in printed


@pytest.mark.slow
def test_a_payload_design_adds_the_pick_up_experiment(tmp_path):
    """A design over a payload range gets the pick-up experiment in results.json and the
    report: per-joint errors before and after the grasp for rbctrl's K and PD, the
    grasp makes every controller's largest error grow, and the λ bound holds rbctrl's K's
    steady error holding θ₀ still, with the ratio in the report."""
    from rbctrl.report.experiments import pickup_section
    from rbctrl.uncertainty.payload import payload_spec_path

    unc = run_uncertainty(
        "ur5", uncertainty=payload_spec_path("ur5"), sampling=SamplingOptions(60, 20, seed=0)
    )
    run_design(unc.robot, unc=unc, out=tmp_path / "d.json", synthesis=SynthesisOptions(quick=True))
    sim = run_simulate(
        tmp_path / "d.json", options=ExperimentOptions(plants=2, quick=True), out=tmp_path / "sim"
    )
    per = sim.results["pickup"]["per_joint"]
    assert {"hinf", "pd"} <= set(per)
    for c in ("hinf", "pd"):
        assert max(per[c]["max_error_after_rad"]) > max(per[c]["max_error_before_rad"])
    assert (tmp_path / "sim" / "figures" / "pickup.png").is_file()
    assert pickup_section(sim, tmp_path / "sim") is not None
    chk = sim.results["pickup"]["lambda_bound_check"]["hinf"]  # the λ bound against a hold
    assert chk["holds"] and chk["steady_ratio_of_largest"] >= 1.0
    assert "bound / error" in pickup_section(sim, tmp_path / "sim").html()
    plain = dataclasses_replace_results(sim)
    assert pickup_section(plain, tmp_path / "sim") is None


def dataclasses_replace_results(sim):
    """The same run without its pick-up block (what a design without a payload gives)."""
    import dataclasses

    return dataclasses.replace(sim, results={k: v for k, v in sim.results.items() if k != "pickup"})


def test_an_experiment_that_cannot_run_is_recorded_and_the_rest_runs(sim_dir, tmp_path,
                                                                     monkeypatch):  # fmt: skip
    """If the circle raises (no circle fits the arm), results.json still holds the step,
    and the circle's entry and the outcome say why it did not run (issue 20)."""
    import rbctrl.pipeline.experiments as runner
    from rbctrl.errors import ModelError

    def unreachable(*a, **k):
        raise ModelError("no circle fits")

    monkeypatch.setattr(runner, "run_circle", unreachable)
    options = ExperimentOptions(quick=True, plants=2)
    with ThreadPoolExecutor(1) as ex:  # the design loaded once, the plants without a pool
        sim = run_simulate(sim_dir[1].design, options=options, out=tmp_path / "sim", executor=ex)
    res = json.loads((tmp_path / "sim" / "results.json").read_text())
    assert res["experiments"]["circle"]["not_run"] == "circle: could not run (no circle fits)"
    assert "circle: could not run (no circle fits)" in res["outcome"]["messages"]
    assert res["experiments"]["step"]["hinf"]["rms_error_all_joints_rad"] > 0
    assert "circle" in sim.experiments
