"""Tests of rbctrl.pipeline.early_runs: baselines run ahead, merged with rbctrl's K."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from rbctrl.control.baselines import PAPER_K, pd_gain
from rbctrl.experiments.options import ExperimentOptions
from rbctrl.files.design_file import LoadedDesign
from rbctrl.pipeline.early_runs import start_early
from rbctrl.pipeline.simulate import run_simulate

OPTS = ExperimentOptions(plants=2, seed=3, quick=True)


@pytest.fixture(scope="module")
def design(rr):
    """A design of the RR arm in memory: a stand-in K for rbctrl's, PD and the paper's K."""
    K = np.hstack([30.0 * np.eye(2), 11.0 * np.eye(2)])
    gains = {"hinf": K, "pd": pd_gain(2), "paper": np.array(PAPER_K)}
    data = {"robot": {"name": rr.name}, "convention": None, "uncertainty": {}}
    return LoadedDesign(rr, gains, data, None)


@pytest.fixture(scope="module")
def all_at_once(design):
    with ThreadPoolExecutor(1) as ex:
        return run_simulate(design, options=OPTS, executor=ex)


def test_baselines_run_ahead_give_the_results_of_one_run(design, all_at_once):
    """With PD and the paper's K run ahead and merged, results.json and every run's arrays
    equal those of one run of all three controllers."""
    with ThreadPoolExecutor(2) as ex:
        early = start_early(design.robot, {k: design.gains[k] for k in ("pd", "paper")}, OPTS, ex)
        merged = run_simulate(design, options=OPTS, executor=ex, early=early)
    np.testing.assert_equal(merged.results, all_at_once.results)
    for name, exp in all_at_once.experiments.items():
        other = merged.experiments[name]
        if name == "monte_carlo":
            assert list(other.q) == list(exp.q)
            for c in exp.q:
                assert np.array_equal(other.q[c], exp.q[c])
            continue
        assert list(other.runs) == list(exp.runs)
        for c, run in exp.runs.items():
            assert np.array_equal(other.runs[c].q, run.q)
            assert np.array_equal(other.runs[c].tau, run.tau)


def test_runs_of_other_gains_are_not_used(design, all_at_once):
    """Runs started for a gain the design does not hold (or other options) are cancelled
    and every controller runs here: the results are still those of one run."""
    with ThreadPoolExecutor(1) as ex:
        early = start_early(design.robot, {"pd": 2.0 * pd_gain(2)}, OPTS, ex)
        assert not early.covers(design.gains, OPTS)
        assert not start_early(design.robot, {"pd": pd_gain(2)}, OPTS, ex).covers(
            design.gains, ExperimentOptions(plants=3, seed=3, quick=True)
        )
        again = run_simulate(design, options=OPTS, executor=ex, early=early)
    np.testing.assert_equal(again.results, all_at_once.results)
