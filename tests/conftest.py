"""Shared fixtures: the RR arm, the UR5, and one quick demo run for demo and browser tests."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

# The known-answer problems of benchmarks/ (bench_lmi, bench_simulation) are test fixtures too.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))


@pytest.fixture(scope="session")
def rr():
    """The bundled two-link arm of the paper (treat as read-only)."""
    from rbctrl.model.robot import Robot

    return Robot.from_name("rr_planar")


@pytest.fixture(scope="session")
def ur5():
    """UR5 from example-robot-data (treat as read-only)."""
    from rbctrl.model.robot import Robot

    return Robot.from_name("ur5")


@pytest.fixture(scope="session")
def quick_demo(tmp_path_factory):
    """Folder written by ``rbctrl demo --quick`` and the command's exit status."""
    from rbctrl.cli import main

    out = tmp_path_factory.mktemp("demo") / "out"
    status = main(["demo", "--quick", "--out", str(out)])
    return out, status
