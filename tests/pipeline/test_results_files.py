"""Tests of rbctrl.pipeline.results_files: the data files of a results folder."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from rbctrl.errors import ModelError
from rbctrl.pipeline.results_files import PendingFigures, write_figures, write_results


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


def _step(seed: int, n: int = 50):
    rng = np.random.default_rng(seed)
    run = SimpleNamespace(t=np.arange(n) * 1e-3, q=rng.normal(size=(n, 2)),
                          q_ref=rng.normal(size=(n, 2)), v=rng.normal(size=(n, 2)))  # fmt: skip
    return SimpleNamespace(runs={"hinf": run})


def test_figures_drawn_beside_are_those_drawn_here(tmp_path):
    """The step figure PendingFigures writes (a forked child) is byte for byte the one
    write_figures writes in this process, and it is on disk once wait returns."""
    exps = {"step": _step(4)}
    write_figures(tmp_path / "here", None, exps)
    pending = PendingFigures()
    pending.figures(tmp_path / "beside", None, exps)
    exps["step"] = _step(5)  # the caller's dict may change: the writer drew a copy
    pending.wait()
    here = (tmp_path / "here" / "figures" / "step.png").read_bytes()
    assert (tmp_path / "beside" / "figures" / "step.png").read_bytes() == here


def test_wait_raises_the_first_error_after_every_writer(tmp_path):
    """A writer's error is raised by wait once all writers are done (the other's file is
    written); a second wait returns at once."""

    def fail():
        raise ModelError("no figure", value=None)

    def write():
        (tmp_path / "late.txt").write_text("ok")

    pending = PendingFigures()
    pending.start(fail)
    pending.start(write)
    with pytest.raises(ModelError, match="no figure"):
        pending.wait()
    assert (tmp_path / "late.txt").read_text() == "ok"
    pending.wait()
