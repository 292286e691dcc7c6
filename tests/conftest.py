"""Shared fixtures: the RR arm, the UR5, and one quick demo run for demo and browser tests."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

# Tests mirror the sub-packages and run with --import-mode=importlib (two test_checks.py);
# the helpers beside this file (chromium.py) and the known-answer problems of benchmarks/
# (bench_lmi, bench_simulation) are importable by name.
_HERE = Path(__file__).resolve().parent
for _path in (_HERE, _HERE.parent / "benchmarks"):
    if str(_path) not in sys.path:
        sys.path.insert(0, str(_path))


@pytest.fixture(scope="session")
def rr():
    """The bundled two-link arm of the paper (treat as read-only)."""
    from rbctrl.model.robot import Robot

    return Robot.from_name("rr_planar")


@pytest.fixture(scope="session")
def rr_frictionless(rr):
    """The RR arm without Coulomb friction (its rest point is unique)."""
    from rbctrl.uncertainty.inertia_sampling import robot_with_body_parameters

    return robot_with_body_parameters(
        rr, rr.dynamic_parameters().reshape(2, 10), coulomb=[0.0, 0.0]
    )


@pytest.fixture(scope="session")
def ur5():
    """UR5 from example-robot-data (treat as read-only)."""
    from rbctrl.model.robot import Robot

    return Robot.from_name("ur5")


@pytest.fixture(scope="session")
def quick_demo(tmp_path_factory):
    """Folder written by ``rbctrl demo --quick`` and the command's exit status."""
    from rbctrl.cli.main import main

    out = tmp_path_factory.mktemp("demo") / "out"
    status = main(["demo", "--quick", "--out", str(out)])
    return out, status


@pytest.fixture(scope="session")
def rr_unc():
    """One RR uncertainty run (200 parameter draws × 60 states, seed 0)."""
    from rbctrl.pipeline.uncertainty import run_uncertainty
    from rbctrl.uncertainty.options import SamplingOptions

    return run_uncertainty("rr_planar", sampling=SamplingOptions(200, 60, seed=0))


@pytest.fixture(scope="session")
def rr_design(rr_unc, tmp_path_factory):
    """The RR design built on :func:`rr_unc`, and the path of its design.json."""
    from rbctrl.pipeline.design import run_design

    path = tmp_path_factory.mktemp("design") / "design.json"
    return run_design(rr_unc.robot, unc=rr_unc, out=path), path
