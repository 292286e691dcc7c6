"""Tests of rbctrl.pipeline.results_files: the data files of a results folder."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np

from rbctrl.pipeline.results_files import write_figures, write_results


def _run(seed: int, n: int = 7):
    rng = np.random.default_rng(seed)
    return SimpleNamespace(t=np.arange(n) * 1e-3, q=rng.normal(size=(n, 2)),
                           q_ref=rng.normal(size=(n, 2)))  # fmt: skip


def test_trajectories_hold_every_run_and_results_json_the_dict(tmp_path):
    """trajectories.npz holds t, q and q_ref of every controller of every experiment (the
    Monte Carlo's t and q per controller) bit for bit, and results.json the given dict."""
    step = SimpleNamespace(runs={"hinf": _run(1), "pd": _run(2)})
    mc = SimpleNamespace(t=np.arange(3) * 0.01, q={"hinf": np.ones((4, 3, 2))}, runs={})
    results = {"seed": 3, "experiments": {"step": {"hinf": {"x": 1.5}}}}
    write_results(tmp_path, {"step": step, "monte_carlo": mc}, results)
    data = np.load(tmp_path / "trajectories.npz")
    assert sorted(data) == sorted(
        [f"step/{c}/{k}" for c in ("hinf", "pd") for k in ("t", "q", "q_ref")]
        + ["monte_carlo/t", "monte_carlo/hinf/q"]
    )
    for c, run in step.runs.items():
        for k in ("t", "q", "q_ref"):
            assert np.array_equal(data[f"step/{c}/{k}"], getattr(run, k))
    assert np.array_equal(data["monte_carlo/hinf/q"], mc.q["hinf"])
    assert json.loads((tmp_path / "results.json").read_text()) == results


def test_an_experiment_where_every_controller_diverged_draws_nothing(tmp_path):
    """No figure (and no figures folder) for experiments without a single run left."""
    write_figures(tmp_path, None, {"step": SimpleNamespace(runs={}),
                                   "monte_carlo": SimpleNamespace(q={})})  # fmt: skip
    assert not (tmp_path / "figures").exists()
