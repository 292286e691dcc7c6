"""Fixtures of the workflow tests: one RR uncertainty run and the design built on it."""

from __future__ import annotations

import pytest

from rbctrl.workflow.design import run_design
from rbctrl.workflow.pipeline import run_uncertainty


@pytest.fixture(scope="session")
def rr_unc():
    return run_uncertainty("rr_planar", n_parameters=200, n_states=60, seed=0)


@pytest.fixture(scope="session")
def rr_design(rr_unc, tmp_path_factory):
    path = tmp_path_factory.mktemp("design") / "design.json"
    return run_design(rr_unc.robot, unc=rr_unc, out=path), path
