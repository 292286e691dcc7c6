"""Tests of rbctrl.control.baselines: the paper's PD and H∞ gains."""

import numpy as np
import pytest

from rbctrl.control.baselines import PAPER_K, closed_loop_gamma, pd_gain
from rbctrl.errors import InvalidInputError
from rbctrl.polytope.build import error_model
from rbctrl.synthesis.lmi import Weights
from rbctrl.synthesis.norms import hinf_norm


def test_pd_gain_section_6_1():
    """ζ = 1, ωn = 1.8 rad/s gives kp = 3.24 and kd = 3.60 (Section 6.1 of the paper)."""
    K = pd_gain(2)
    assert K == pytest.approx(np.array([[3.24, 0, 3.6, 0], [0, 3.24, 0, 3.6]]))
    with pytest.raises(InvalidInputError, match="omega_n=-1"):
        pd_gain(2, omega_n=-1)


def test_pd_poles_are_critically_damped():
    """With η = I the PD closed loop has a double pole at −ωn per joint."""
    v = error_model(np.eye(3), np.eye(3))
    ev = np.linalg.eigvals(v.A - v.B @ pd_gain(3, omega_n=2.0))
    assert np.allclose(ev, -2.0, atol=1e-6)


def test_paper_k_poles():
    """The paper's K of Eq. (39) places the poles near −98, −55, −2.56 ± 0.03j on vertex (37)."""
    v = error_model(np.array([[1.0006, 0], [0.0016, 1.0003]]), np.diag([64.0, 320.0]))
    ev = np.sort_complex(np.linalg.eigvals(v.A - v.B @ PAPER_K))
    assert ev[0].real == pytest.approx(-98.4, abs=0.5) and ev[1].real == pytest.approx(
        -54.8, abs=0.5
    )
    assert ev[2].real == pytest.approx(-2.56, abs=0.01)


def test_closed_loop_gamma_is_max_over_vertices():
    """closed_loop_gamma is the largest per-vertex norm; scaling φ by 3 scales γ by 3."""
    w = Weights(rho=0.0)
    vs = [error_model(np.eye(1), np.eye(1) * p) for p in (1.0, 3.0)]
    K = pd_gain(1)
    g = closed_loop_gamma(K, vs, w)
    C, D = w.matrices(1)
    ref = max(hinf_norm(v.A - v.B @ K, v.B1, C - D @ K, np.zeros((2, 1))) for v in vs)
    assert g == pytest.approx(ref)
    # the φ = 3 vertex is exactly 3× the φ = 1 vertex
    one = hinf_norm(vs[0].A - vs[0].B @ K, vs[0].B1, C, np.zeros((2, 1)))
    assert g == pytest.approx(3 * one)


def test_baseline_gains_match_their_parts():
    """baseline_gains holds PD (and for the paper's arm only, the paper's K), γ from
    closed_loop_gamma."""
    from bench_lmi import rr_box_vertices

    from rbctrl.control.baselines import baseline_gains
    from rbctrl.model.robot import Robot
    from rbctrl.synthesis.weights import DEFAULT_WEIGHTS

    vs = rr_box_vertices()
    out = baseline_gains(Robot.from_name("rr_planar"), vs, DEFAULT_WEIGHTS)
    assert set(out) == {"pd", "paper"}
    assert np.array_equal(out["pd"]["K"], pd_gain(2))
    assert np.array_equal(out["paper"]["K"], np.array(PAPER_K))
    for entry in out.values():
        assert entry["gamma"] == closed_loop_gamma(entry["K"], vs, DEFAULT_WEIGHTS)


def test_baseline_ks_are_the_gains_of_baseline_gains():
    """baseline_ks gives, before any design, exactly the gains baseline_gains scores."""
    from bench_lmi import rr_box_vertices

    from rbctrl.control.baselines import baseline_gains, baseline_ks
    from rbctrl.model.robot import Robot
    from rbctrl.synthesis.weights import DEFAULT_WEIGHTS

    robot = Robot.from_name("rr_planar")
    ks, scored = baseline_ks(robot), baseline_gains(robot, rr_box_vertices(), DEFAULT_WEIGHTS)
    assert list(ks) == list(scored)
    for name, K in ks.items():
        assert np.array_equal(K, scored[name]["K"])


def test_the_papers_k_only_for_the_papers_arm(tmp_path):
    """Another two-joint arm — here a copy of the bundled URDF in another folder — gets PD
    only: the paper's arm is the bundled rr_planar model, not any arm with nv = 2."""
    import shutil

    from bench_lmi import rr_box_vertices

    from rbctrl.control.baselines import baseline_gains, is_paper_arm
    from rbctrl.model.catalogue import bundled_dir
    from rbctrl.model.robot import Robot
    from rbctrl.synthesis.weights import DEFAULT_WEIGHTS

    copy = tmp_path / "two_link.urdf"
    shutil.copy(bundled_dir() / "rr_planar.urdf", copy)
    other = Robot.from_urdf(copy)
    assert other.nv == 2 and not is_paper_arm(other)
    assert is_paper_arm(Robot.from_name("rr_planar"))
    assert set(baseline_gains(other, rr_box_vertices(), DEFAULT_WEIGHTS)) == {"pd"}
