"""Tests of rbctrl.experiments.pickup and payload_sweep, and the payload design end to end."""

from __future__ import annotations

import numpy as np
import pytest
from lambda_cases import K_RR, stand_in_bound

from rbctrl.control.baselines import pd_gain
from rbctrl.errors import SimulationError
from rbctrl.experiments.payload_sweep import payload_sweep, plot_payload_sweep
from rbctrl.experiments.pickup import plot_pickup, run_hold_check, run_pickup
from rbctrl.polytope.build import build_polytope
from rbctrl.polytope.vertex import error_model
from rbctrl.simulation.simulator import simulate
from rbctrl.simulation.trajectories import JointStep
from rbctrl.synthesis.norms import closed_loop, hinf_norm
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS
from rbctrl.uncertainty.payload import fix_payload_mass, payload_spec_path
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec

STIFF = np.hstack([400.0 * np.eye(6), 40.0 * np.eye(6)])


@pytest.fixture(scope="module")
def payload_spec(ur5):
    return load_spec(ur5, payload_spec_path("ur5"))


def test_split_run_equals_one_run(ur5):
    """With no payload and no noise, the two joined segments equal one continuous run."""
    from rbctrl.control.controller import ComputedTorque
    from rbctrl.experiments.setup import start_configuration, step_goal

    q0 = start_configuration(ur5)
    traj = JointStep(q0, step_goal(ur5, q0))
    res = run_pickup(ur5, {"k": STIFF}, 0.0, t_pick=0.1, duration=0.2, trajectory=traj, noise=None)
    ref = simulate(ur5, ComputedTorque(ur5, STIFF), traj, duration=0.2)
    run = res.runs["k"]
    np.testing.assert_allclose(run.t, ref.t, atol=1e-12)
    np.testing.assert_allclose(run.q, ref.q, atol=1e-10)
    np.testing.assert_allclose(run.tau, ref.tau, atol=1e-8)


def test_pickup_disturbs_both_controllers(ur5):
    """A 3 kg pick-up raises every controller's joint error after t_pick above its error before."""
    gains = {"stiff": STIFF, "pd": pd_gain(6)}
    res = run_pickup(ur5, gains, 3.0, t_pick=0.3, duration=0.6)
    for name in gains:
        assert (
            res.after[name].max_error_all_joints_rad
            > 10 * res.before[name].max_error_all_joints_rad
        )
        assert len(res.per_joint()[name]["max_error_after_rad"]) == 6
    assert res.to_dict()["settings"]["mass_kg"] == 3.0
    fig = plot_pickup(res)
    assert len(fig.axes) == 6 and len(fig.axes[0].lines) == 3  # two controllers + t_pick


def test_pickup_time_must_be_a_tick(ur5):
    """t_pick outside the horizon or off the control grid is refused."""
    with pytest.raises(SimulationError, match="t_pick"):
        run_pickup(ur5, {"pd": pd_gain(6)}, 1.0, t_pick=0.5, duration=0.4)
    with pytest.raises(SimulationError, match="t_pick"):
        run_pickup(ur5, {"pd": pd_gain(6)}, 1.0, t_pick=0.1005, duration=0.4)


def test_sweep_at_zero_mass_is_the_nominal_plant(ur5, payload_spec, tmp_path):
    """Payload-only spec: the sweep at 0 kg is the worst nominal-plant norm at the states."""
    from dataclasses import replace

    spec = replace(
        payload_spec, parameters=tuple(p for p in payload_spec.parameters if p.target == "payload")
    )
    sweep = payload_sweep(ur5, spec, {"pd": pd_gain(6)}, [0.0, 3.0], n_parameters=2, n_states=6)
    states = sample_error_models(ur5, fix_payload_mass(spec, 0.0), 2, 6, seed=0).q
    C, D = DEFAULT_WEIGHTS.matrices(6)
    norms = [
        hinf_norm(
            *closed_loop(
                error_model(np.eye(6), np.linalg.inv(ur5.mass_matrix(q))), pd_gain(6), C, D
            )
        )
        for q in states
    ]
    assert sweep.worst_norm["pd"][0] == pytest.approx(max(norms), rel=1e-6)
    assert sweep.stable_fraction["pd"].tolist() == [1.0, 1.0]
    fig = plot_payload_sweep(sweep, tmp_path / "sweep.png")
    assert (tmp_path / "sweep.png").stat().st_size > 0 and len(fig.axes) == 1


def test_polytope_vertices_stay_invertible(ur5, payload_spec):
    """Every PCA-box vertex of the 0–3 kg payload (auto's fallback) has eig(η) ≥ ½ the
    smallest sampled one, and every corner of the auto (hybrid) set's box an invertible η."""
    s = sample_error_models(ur5, payload_spec, 200, 50, seed=0)
    poly = build_polytope(s, "pca")
    low = min(np.linalg.eigvals(v.eta).real.min() for v in poly.vertices)
    assert low >= 0.5 * np.linalg.eigvals(s.eta).real.min() - 1e-9
    assert np.linalg.eigvals(s.eta).real.min() < 0.7  # the payload is in the samples
    hybrid = build_polytope(s, "auto")
    assert hybrid.method == "hybrid"
    assert min(np.linalg.eigvals(v.eta).real.min() for v in hybrid.vertices) > 0


@pytest.mark.slow
def test_ur5_payload_design_certifies(ur5):
    """A UR5 design over a 0–3 kg payload certifies on fresh plants that carry the payload."""
    from rbctrl.pipeline.design import run_design
    from rbctrl.uncertainty.options import SamplingOptions

    d = run_design(ur5, uncertainty=payload_spec_path("ur5"), sampling=SamplingOptions(100, 30))
    assert d.certified()
    assert np.linalg.eigvals(d.uncertainty.fresh.eta).real.min() < 0.7
    assert d.uncertainty.spec.to_dict()["payload"]["mass_range_kg"] == [0.0, 3.0]


def test_pickup_records_bound_over_error(rr_frictionless):
    """run_pickup with a λ bound records, per joint, the steady bound over the error of a
    hold at q0 after the pick-up (which equals the rest error |K_p⁻¹M̂⁻¹(g_loaded − ĝ)| at
    the configuration reached) and the peak bound over max |e| after t_pick."""
    from rbctrl.uncertainty.payload import attach_payload, make_payload

    robot = rr_frictionless
    q = np.array([0.6, 0.9])
    bound = stand_in_bound([0.5, 0.4], [0.8, 0.7])
    res = run_pickup(
        robot, {"k": K_RR}, 0.3, t_pick=0.1, duration=1.0, q0=q, lambda_bound=bound,
        hold_duration=4.0,
    )  # fmt: skip
    chk = res.bound_check["k"]
    loaded = attach_payload(robot, make_payload(robot, 0.3), 0.3)
    hold = run_hold_check(robot, K_RR, bound, [0.3], [q], duration=4.0)
    rest = hold.rest[0, 0]
    dg = loaded.gravity(rest) - robot.gravity(rest)
    ref = np.abs(np.linalg.solve(K_RR[:, :2], np.linalg.solve(robot.mass_matrix(rest), dg)))
    np.testing.assert_allclose(chk["steady_error_rad"], ref, rtol=1e-5)
    np.testing.assert_allclose(chk["steady_ratio"], bound.per_joint_steady / ref, rtol=1e-5)
    peak = np.asarray(res.after["k"].max_error_per_joint_rad)
    np.testing.assert_allclose(chk["peak_ratio"], bound.per_joint_peak / peak)
    assert chk["holds"] == bool(np.all(ref <= bound.per_joint_steady))
    assert res.to_dict()["lambda_bound_check"]["k"]["steady_bound_rad"] == [0.5, 0.4]
