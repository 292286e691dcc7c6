"""Fixtures of the pipeline tests: one quick RR design and its simulated results folder."""

from __future__ import annotations

import pytest

from rbctrl.experiments.options import ExperimentOptions
from rbctrl.pipeline.design import run_design
from rbctrl.pipeline.simulate import run_simulate
from rbctrl.pipeline.uncertainty import run_uncertainty
from rbctrl.synthesis.options import SynthesisOptions
from rbctrl.uncertainty.options import SamplingOptions


@pytest.fixture(scope="session")
def design_path(tmp_path_factory):
    unc = run_uncertainty("rr_planar", sampling=SamplingOptions(100, 40, seed=0))
    path = tmp_path_factory.mktemp("runner") / "design.json"
    run_design(unc.robot, unc=unc, synthesis=SynthesisOptions(quick=True), out=path)
    return path


@pytest.fixture(scope="session")
def sim_dir(design_path):
    out = design_path.parent / "sim"
    opts = ExperimentOptions(plants=3, seed=1, quick=True)
    sim = run_simulate(design_path, experiment="all", options=opts, out=out)
    return out, sim
