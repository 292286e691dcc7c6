"""Tests of rbctrl.experiments.metrics against closed-form curves."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rbctrl.experiments.metrics import compute_metrics, overshoot, settling_time, workspace_error
from rbctrl.model.robot import Robot


def test_settling_time_of_first_order_response():
    """y = 1 − e^{−t} enters the 2 % band at t = ln 50."""
    t = np.linspace(0, 10, 100001)
    y = (1 - np.exp(-t))[:, None]
    assert settling_time(t, y, [0.0], [1.0]) == pytest.approx(math.log(50), abs=1e-3)
    assert settling_time(t[:30000], y[:30000], [0.0], [1.0]) == math.inf


def test_overshoot_in_percent():
    """A response peaking at 1.3 for a unit step overshoots by 30 %."""
    y = np.array([[0.0], [1.3], [1.0]])
    assert overshoot(y, [0.0], [1.0]) == pytest.approx(30.0)
    assert overshoot(-y, [0.0], [-1.0]) == pytest.approx(30.0)


def test_workspace_error_is_the_chord_of_the_rr_arm():
    """Turning the extended RR arm by δ moves its tip by the chord 2·0.5·sin(δ/2)."""
    rr = Robot.from_name("rr_planar")
    d = np.array([0.0, 0.1, 0.2])
    q = np.column_stack([d, np.zeros(3)])
    err = workspace_error(rr, q, np.zeros((3, 2)))
    assert np.allclose(err, 2 * 0.5 * np.sin(d / 2), atol=1e-12)


def test_compute_metrics_of_synthetic_run():
    """RMS and peak values match their definitions on a synthetic run."""
    t = np.linspace(0, 1, 11)
    e = np.column_stack([np.full(11, 0.1), np.full(11, -0.2)])
    run = SimpleNamespace(t=t, e=e, tau=2 * e, q=np.zeros((11, 2)), q_ref=e)
    m = compute_metrics(run)
    assert m.rms_error == pytest.approx(math.sqrt((0.01 + 0.04) / 2))
    assert m.max_error == pytest.approx(0.2) and m.peak_torque == pytest.approx(0.4)
    d = m.to_dict()
    assert d["workspace_rms"] is None and d["max_error_per_joint"] == pytest.approx([0.1, 0.2])
