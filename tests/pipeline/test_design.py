"""Tests of rbctrl.pipeline.design: the end-to-end design, its certificate and design.json."""

from __future__ import annotations

import json
from functools import partial

import numpy as np
import pytest

from rbctrl.certify import checks
from rbctrl.certify.sampled_data import SampledDataWarning
from rbctrl.core.io import to_jsonable
from rbctrl.errors import InvalidInputError
from rbctrl.files.design_file import load_design
from rbctrl.pipeline._beside import beside
from rbctrl.pipeline.design import run_design
from rbctrl.pipeline.uncertainty import run_uncertainty
from rbctrl.synthesis.lmi import GainBlowupWarning
from rbctrl.synthesis.options import SynthesisOptions
from rbctrl.synthesis.regions import PoleRegion
from rbctrl.synthesis.weights import Weights
from rbctrl.uncertainty.options import SamplingOptions


def test_rr_default_design_is_certified(rr_design):
    """The RR default design has finite gains, regional poles and a verified γ."""
    design, _ = rr_design
    res = design.result
    assert np.abs(res.K).max() <= 1e4
    assert res.status == "optimal"
    region = res.region
    for poles in res.poles:
        assert poles.real.max() < -region.alpha * (1 - 1e-4)
        assert np.abs(poles).max() < region.radius * (1 + 1e-4)
    assert np.max(res.hinf_norms) <= res.gamma * (1 + 1e-4)
    assert design.check.stable_fraction == 1.0
    assert design.check.within_gamma_fraction >= 0.99
    assert design.coverage >= 0.99
    assert design.certified()


def test_design_json_keys_and_round_trip(rr_design):
    """design.json holds the documented keys and reads back to the same gains."""
    design, path = rr_design
    data = json.loads(path.read_text())
    for key in ("rbctrl_version", "robot", "convention", "uncertainty", "polytope"):
        assert key in data
    assert data["convention"] == "x = [e; de], e = q_ref - q, u = -K x"
    for key in ("eta", "lambda", "phi", "parameters", "state_ranges", "seed"):
        assert key in data["uncertainty"]
    v0 = data["polytope"]["vertices"][0]
    assert set(v0) == {"A", "B", "B1", "C", "D", "D1"}
    np.testing.assert_array_equal(np.array(v0["B"])[:2], 0.0)
    for key in ("K", "gamma", "pole_region", "weights", "status", "solver"):
        assert key in data["controller"]
    for key in ("vertex_hinf_norms", "vertex_max_real_pole", "fresh_samples"):
        assert key in data["verification"]
    assert set(data["baselines"]) == {"pd", "paper"}
    loaded = load_design(path)
    np.testing.assert_allclose(loaded.gains["hinf"], design.result.K)
    np.testing.assert_allclose(loaded.gains["pd"][:, :2], 3.24 * np.eye(2))
    assert loaded.robot.joint_names == ("joint1", "joint2")


def test_baselines_on_the_same_polytope(rr_design):
    """PD's γ on the polytope is far above the H∞ designs' (Section 6.1's PD is slow)."""
    design, _ = rr_design
    assert design.baselines["pd"]["gamma"] > 10 * np.max(design.result.hinf_norms)
    assert np.isfinite(design.baselines["paper"]["gamma"])


def test_paper_mode_blows_up(rr_unc):
    """Eq. (35) solved literally on the paper's vertices drives the gains past 1e4, and the
    poles past the Nyquist rate of the 1 ms control period."""
    with pytest.warns(GainBlowupWarning), pytest.warns(SampledDataWarning):
        design = run_design(
            rr_unc.robot, unc=rr_unc, synthesis=SynthesisOptions(paper=True), verbose=True
        )
    assert design.checks.sampled_data.nyquist_ratio > 1.0
    assert design.checks.scenario is None
    assert design.polytope.method == "paper"
    assert np.abs(design.result.K).max() > 1e4


@pytest.mark.slow
def test_six_joint_arm_designs_and_is_judged_at_searched_states():
    """Unitree's Z1 (6 joints, no other test designs it) designs a bounded K within γ at every
    vertex, and its 299 fresh plants are judged with the state search (at least the three
    worst searched), "verified" exactly when ≥ 99 % stay within γ."""
    unc = run_uncertainty("z1", sampling=SamplingOptions(200, 50, seed=0))
    design = run_design(unc.robot, unc=unc)
    assert design.robot.nv == 6
    assert np.abs(design.result.K).max() <= 1e4
    assert np.max(design.result.hinf_norms) <= design.result.gamma * (1 + 1e-4)
    chk = design.check
    assert chk.n == 299 and chk.stable_fraction == 1.0 and chk.searched >= 3
    assert design.certified() == (chk.within_gamma_fraction >= 0.99)


def test_design_reuses_the_uncertainty_polytope(rr_unc, rr_design):
    """run_design certifies the very polytope run_uncertainty built, with its coverage."""
    design, _ = rr_design
    assert design.polytope is rr_unc.polytopes["auto"]
    assert design.coverage == rr_unc.coverage[design.polytope.method]


#: The blocks of design.json drawn from the seed (directly, or through the samples they are
#: computed from) and, apart, those that depend on the request only.
SEEDED = {
    "uncertainty": ("seed", "eta", "lambda", "phi", "lambda_ratio"),
    "polytope": ("vertices", "coverage"),
    "controller": ("K", "gamma"),
    "verification": ("vertex_hinf_norms", "fresh_worst_norm"),
    "baselines": ("pd", "paper"),
    "certificates": ("polytope", "sampled"),
    "worst_case": ("xi", "values", "norm", "start_norm"),
    "worst_plant": None,
    "sampled_data": ("hinf_norms", "spectral_radius"),
}
UNSEEDED = {
    "robot": None,
    "uncertainty": ("parameters", "state_ranges", "n_parameter_samples", "n_state_samples"),
    "polytope": ("method", "n_polytope_vertices"),
    "controller": ("pole_region", "weights", "mode"),
    "worst_case": ("parameters", "k_sigma"),
}


def _pick(data: dict, block: str, keys) -> dict:
    body = data[block]
    return body if keys is None else {k: body[k] for k in keys}


@pytest.fixture(scope="module")
def seeded_pair(monkeypatch_module, tmp_path_factory):
    """Two quick designs of the RR arm, seed 0 and seed 7, and the worst-case seeds used
    (written to a file: the search may run in a forked second process)."""
    log = tmp_path_factory.mktemp("seeds") / "used.txt"
    real = checks.worst_case

    def spy(*args, **kwargs):
        with open(log, "a") as fh:
            fh.write(f"{kwargs['seed']}\n")
        return real(*args, **kwargs)

    monkeypatch_module.setattr(checks, "worst_case", spy)
    quick = SynthesisOptions(quick=True)

    def doc(s: int) -> dict:
        sampling = SamplingOptions(60, 10, (20, 20), seed=s)
        return to_jsonable(run_design("rr_planar", sampling=sampling, synthesis=quick).to_dict())

    other = beside(partial(doc, 7))  # the two designs side by side (2 cores)
    docs = [doc(0), other.result()]
    return docs, sorted(int(line) for line in log.read_text().split())


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as mp:
        yield mp


def test_seed_changes_every_seeded_block(seeded_pair):
    """seed = 7 against seed = 0 changes every seeded block of design.json (samples,
    polytope, K and γ, the fresh-plant check, baselines, certificates, worst case,
    sampled-data check) and leaves the request's own blocks as they were."""
    (a, b), _ = seeded_pair
    for block, keys in SEEDED.items():
        pa, pb = _pick(a, block, keys), _pick(b, block, keys)
        for key in pa if keys is not None else [None]:
            va, vb = (pa, pb) if key is None else (pa[key], pb[key])
            assert va != vb, f"{block}.{key} is the same with seed 7 as with seed 0"
    for block, keys in UNSEEDED.items():
        assert _pick(a, block, keys) == _pick(b, block, keys), block


def test_seed_reaches_the_worst_case_search(seeded_pair):
    """The worst-case search is seeded with the design's seed (it used to fall back to 0)."""
    _, used = seeded_pair
    assert used == [0, 7]


def test_synthesis_options_reach_the_lmi(rr_unc):
    """The region, the weights and the gain bound of SynthesisOptions are those solved."""
    opts = SynthesisOptions(
        region=PoleRegion(alpha=2.0, radius=80.0),
        weights=Weights(rho=0.05),
        k_bound=400.0,
        quick=True,  # the checks' budgets do not reach the LMI
    )
    design = run_design(rr_unc.robot, unc=rr_unc, synthesis=opts)
    res = design.result
    assert res.region == opts.region and res.weights == opts.weights
    assert np.linalg.norm(res.K, 2) <= 400.0 * (1 + 1e-6)
    for poles in res.poles:
        assert poles.real.max() < -2.0 * (1 - 1e-4) and np.abs(poles).max() < 80.0 * (1 + 1e-4)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"polytope": "sphere"},
        {"region": PoleRegion(alpha=1.0, radius=None)},
        {"weights": {"rho": 0.1}},
        {"k_bound": 0.0},
    ],
)
def test_synthesis_options_refuse_bad_values(kwargs):
    """An unknown polytope, a region without a disk, loose weights, k_bound ≤ 0 are refused."""
    with pytest.raises(InvalidInputError):
        SynthesisOptions(**kwargs)


def test_the_paper_region_may_lack_a_disk():
    """In paper mode (no region at all) a region without a disk is accepted."""
    opts = SynthesisOptions(region=PoleRegion(alpha=1.0, radius=None), paper=True)
    assert opts.method == "paper" and not opts.bounds_gain


def test_hybrid_design_is_calibrated_and_reads_back(rr_unc, tmp_path):
    """``polytope="hybrid"``: the set is calibrated on independent draws, its coverage of
    100 000 further independent draws (quick too) is ≥ 99 % with an interval around it, every
    check model is within γ, its full-block residual has one scalar multiplier per box
    corner, and design.json is accepted by the loader with the same K."""
    out = tmp_path / "hybrid.json"
    options = SynthesisOptions(polytope="hybrid", quick=True)
    design = run_design(rr_unc.robot, unc=rr_unc, synthesis=options, out=out)
    p = design.checks.polytope
    assert design.polytope.method == "hybrid" and "calibrated" in design.polytope.description
    assert p.n_samples == 100_000 and p.coverage >= 0.99
    assert p.coverage_low <= p.coverage <= p.coverage_high
    assert max(design.result.hinf_norms) <= design.result.gamma * (1 + 1e-4)
    assert "full-block" in design.polytope.description and design.result.multipliers == 1
    assert len(design.result.epsilon) == len(design.polytope.centers)
    loaded = load_design(out)
    np.testing.assert_allclose(loaded.gains["hinf"], design.result.K)


@pytest.mark.slow
def test_auto_falls_back_to_the_pca_box_for_a_gain_bound():
    """On a 6-joint arm ``auto`` designs over the calibrated hybrid set (a set certificate
    over ≥ 99 % of the quick coverage draws); with a gain bound, which that set's LMI does
    not take, it falls back to the 16-vertex PCA box with cutting planes, names the hybrid
    attempt in the set's description, and keeps ‖K‖₂ within the bound."""
    unc = run_uncertainty("ur5", sampling=SamplingOptions(100, 20, seed=0))
    hybrid = run_design(unc.robot, unc=unc, synthesis=SynthesisOptions(quick=True))
    assert hybrid.polytope.method == "hybrid" and hybrid.checks.guarantee == "polytope"
    options = SynthesisOptions(quick=True, k_bound=2000.0)
    bounded = run_design(unc.robot, unc=unc, synthesis=options)
    assert bounded.polytope.method == "pca" and len(bounded.polytope.vertices) == 16
    assert "hybrid set was tried first: InvalidInputError" in bounded.polytope.description
    assert np.linalg.norm(bounded.result.K, 2) <= 2000.0 * (1 + 1e-6)


def _numbers(doc: dict) -> dict:
    """design.json without its timings."""
    doc = json.loads(json.dumps(to_jsonable(doc)))
    for key in ("compile_time", "solve_time"):
        doc["controller"].pop(key)
    return doc


def test_draws_beside_the_build_give_the_sequential_design(monkeypatch):
    """A hybrid design whose calibration, coverage and fresh-plant draws run in forked
    children beside the sampling, the build and the LMI gives the design.json of the same
    design run in one process."""
    import rbctrl.pipeline._beside as beside_mod
    import rbctrl.pipeline.design as design_mod

    for table in (design_mod.CALIBRATION_DRAWS, checks.COVERAGE_DRAWS):  # smaller, same path
        monkeypatch.setitem(table, "quick", 4000)
    monkeypatch.setitem(checks.WORST_CASE_BUDGET, "quick", (8, 2, 3, False))
    sampling = SamplingOptions(60, 15, seed=3)
    options = SynthesisOptions(polytope="hybrid", quick=True)
    forked = run_design("rr_planar", sampling=sampling, synthesis=options)
    monkeypatch.setattr(beside_mod, "_can_fork", lambda: False)
    alone = run_design("rr_planar", sampling=sampling, synthesis=options)
    assert forked.polytope.method == "hybrid"
    assert _numbers(forked.to_dict()) == _numbers(alone.to_dict())


@pytest.mark.slow
def test_a_set_shaped_on_independent_pairs_certifies_a_smaller_gamma():
    """On UR5 (quick sampling, seed 0) the hybrid set shaped on independent (draw, state)
    pairs, calibrated on the same further draws, certifies a smaller γ than the one shaped on
    the build samples' N × S grid, and its box needs less rescaling at calibration."""
    from rbctrl.polytope.calibrated import (
        CALIBRATION_SHARE,
        calibrate,
        calibration_points,
        shaped_hybrid,
    )
    from rbctrl.polytope.hybrid import hybrid_set
    from rbctrl.synthesis.norm_bounded import synthesize_norm_bounded

    unc = run_uncertainty("ur5", sampling=SamplingOptions(100, 20, seed=0))
    pts = calibration_points(unc.robot, unc.spec, seed=0, count=20_000)
    sets = {
        "build": hybrid_set(unc.samples),
        "paired": shaped_hybrid(unc.robot, unc.spec, seed=0),
    }
    gamma, stretch = {}, {}
    for name, uset in sets.items():
        cal = calibrate(uset, pts, CALIBRATION_SHARE)
        stretch[name] = float(np.max(cal.frame.half / uset.frame.half))
        opts = SynthesisOptions()
        res = synthesize_norm_bounded(
            cal, multipliers="full", region=opts.region, weights=opts.weights
        )
        gamma[name] = res.gamma
    assert gamma["paired"] < gamma["build"]
    assert stretch["paired"] < stretch["build"]
