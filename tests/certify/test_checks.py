"""Tests of rbctrl.certify.checks: named certificates and their headline."""

from __future__ import annotations

import inspect
from dataclasses import replace

from rbctrl.certify.checks import CONTROL_PERIOD
from rbctrl.simulation.simulator import simulate


def test_control_period_is_the_simulation_period():
    """The sampled-data check uses the control period the simulation runs at."""
    assert CONTROL_PERIOD == inspect.signature(simulate).parameters["dt"].default


def test_rr_headline_names_both_certificates(rr_design):
    """The RR box (≥ 99 % coverage of independent draws) carries a polytope certificate with
    its Clopper–Pearson interval, and 299 plants judged at their worst state give ε ≤ 1 %."""
    design, _ = rr_design
    checks = design.checks
    assert checks.guarantee == "polytope"
    text = checks.headline()
    assert text.startswith("polytope certificate: one W over the hull of 64 vertices")
    p = checks.polytope
    assert p.n_samples == 100_000 and p.coverage_low <= p.coverage <= p.coverage_high
    assert "(each parameter draw at its own state)" in text
    s = checks.sampled
    assert s.n_samples == 299 and "worst of 50 states" in s.unit
    if s.n_within == 299:
        assert "P(gamma exceeded) <= 1.00 % at 95 % confidence" in text
    n_draws = design.uncertainty.samples.n_parameter_samples
    assert checks.scenario is not None and checks.scenario.n_samples == n_draws
    assert "CERTIFIED" not in design.summary() and "certified" not in design.summary().lower()


def test_low_coverage_says_the_guarantee_is_sampled(rr_design):
    """Below 99 % coverage the headline says plainly that the guarantee is sampled."""
    design, _ = rr_design
    low = replace(design.checks, polytope=replace(design.checks.polytope, coverage=0.0))
    assert low.guarantee == "sampled"
    assert low.headline().startswith("the guarantee is SAMPLED, not a polytope certificate")
    assert "P(gamma exceeded) <=" in low.headline()


def test_worst_plant_and_sampled_data_in_design_json(rr_design):
    """design.json maps the worst plant's mass parameters to values [kg] and records the
    discrete-time check at dt = 1 ms, with the worst norm within γ on the certified RR arm."""
    design, _ = rr_design
    doc = design.to_dict()
    assert set(doc["worst_plant"]) == {"link1.mass", "link2.mass"}
    assert doc["worst_case"]["ratio"] <= 1.0
    assert doc["sampled_data"]["dt"] == 1e-3 and doc["sampled_data"]["stable"]
    assert doc["certificates"]["guarantee"] == "polytope"


def test_ellipsoid_design_names_its_set(rr_unc):
    """A design over the ellipsoid states a set certificate with its measured coverage of
    100 000 independent draws in quick mode too and every check model within γ."""
    from rbctrl.pipeline.design import run_design
    from rbctrl.synthesis.options import SynthesisOptions

    options = SynthesisOptions(polytope="ellipsoid", quick=True)
    design = run_design(rr_unc.robot, unc=rr_unc, synthesis=options)
    p = design.checks.polytope
    assert design.polytope.method == "ellipsoid" and p.set_name.startswith("ellipsoid")
    assert p.n_samples == 100_000 and p.coverage_low <= p.coverage <= p.coverage_high
    assert "set certificate" in design.checks.headline()
    assert max(design.result.hinf_norms) <= design.result.gamma * (1 + 1e-4)


def test_set_coverage_equals_the_naive_pairs(rr_unc, monkeypatch):
    """The coverage of the design's box measured on the pair-by-pair draws equals the one
    measured on the same pairs taken from the full sampler's diagonal (to 1e-6), over
    several batches and a partial last one."""
    from rbctrl.certify import checks
    from rbctrl.certify.samples import independent_models
    from rbctrl.polytope.build import build_polytope
    from rbctrl.uncertainty.sampling import sample_error_models

    box = build_polytope(rr_unc.samples, "box")
    monkeypatch.setattr(checks, "COVERAGE_BATCH", 400)  # the naive path computes batch² pairs
    fast = checks.set_coverage(rr_unc.robot, rr_unc.spec, box, seed=2, count=1500)
    monkeypatch.setattr(
        checks,
        "paired_error_models",
        lambda robot, spec, count, seed, batch: independent_models(
            sample_error_models, robot, spec, count, seed, batch=batch
        ),
    )
    naive = checks.set_coverage(rr_unc.robot, rr_unc.spec, box, seed=2, count=1500)
    assert fast[1] == naive[1] == 1500 and abs(fast[0] - naive[0]) <= 1e-6
    assert 0.5 < fast[0] <= 1.0
