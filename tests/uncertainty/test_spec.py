"""Tests of rbctrl.uncertainty.spec: the Eq. (15) parameter specification."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import UncertaintyError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.uncertainty.spec import default_spec, load_spec


def write(tmp_path, text):
    path = tmp_path / "u.toml"
    path.write_text(text)
    return path


def test_rr_spec_is_table_1(rr):
    """The bundled RR file holds Table 1's σ and the paper's state box."""
    spec = load_spec(rr, locate_robot("rr_planar").uncertainty)
    sig = {p.name: p.sigma_percent for p in spec.parameters}
    assert sig == {
        "link1.mass": 0.0653,
        "joint1.friction": 0.2602,
        "joint1.damping": 0.0455,
        "link2.mass": 0.0291,
        "joint2.friction": 0.2611,
        "joint2.damping": 0.0385,
    }
    means = {p.name: p.mean for p in spec.parameters}
    assert means["link1.mass"] == pytest.approx(0.2504)
    assert means["joint2.damping"] == pytest.approx(1.0018)
    np.testing.assert_allclose(spec.q_range, [[0, np.pi], [0, np.pi]])
    np.testing.assert_allclose(spec.v_range, [[-1, 1], [-1, 1]])


def test_default_spec_skips_zero_means():
    """The default spec gives 1 % to every link mass and only to non-zero frictions."""
    ur5 = Robot.from_name("ur5")
    spec = default_spec(ur5)
    assert {p.kind for p in spec.parameters} == {"mass"}  # UR5's URDF has no friction
    assert all(p.sigma_percent == 1.0 for p in spec.parameters)
    assert len(spec.parameters) == len(ur5.links)
    assert spec.q_range.shape == (6, 2) and np.all(spec.q_range[:, 1] <= np.pi)


def test_unknown_parameter_lists_valid_names(rr, tmp_path):
    """An unknown parameter name raises UncertaintyError listing the valid names."""
    path = write(tmp_path, '[parameters]\n"link9.mass" = { sigma_percent = 1 }\n')
    with pytest.raises(UncertaintyError, match="link1.mass.*joint2.friction"):
        load_spec(rr, path)


@pytest.mark.parametrize("sigma", ["-1", "nan", "100", "250", '"x"'])
def test_bad_sigma_refused(rr, tmp_path, sigma):
    """σ negative, NaN, ≥ 100 % or non-numeric raises UncertaintyError."""
    path = write(tmp_path, f'[parameters]\n"link1.mass" = {{ sigma_percent = {sigma} }}\n')
    with pytest.raises(UncertaintyError, match="sigma_percent"):
        load_spec(rr, path)


def test_bad_ranges_refused(rr, tmp_path):
    """A state range with lo > hi, the wrong count or inf raises UncertaintyError."""
    for q in ("[[1, 0], [0, 1]]", "[[0, 1]]", "[[0, inf], [0, 1]]"):
        with pytest.raises(UncertaintyError, match="states.q"):
            load_spec(rr, write(tmp_path, f"[states]\nq = {q}\n"))


def test_mean_must_match_urdf(rr, tmp_path):
    """A mean that contradicts the URDF raises UncertaintyError."""
    path = write(tmp_path, '[parameters]\n"link1.mass" = { mean = 0.3, sigma_percent = 1 }\n')
    with pytest.raises(UncertaintyError, match="differs"):
        load_spec(rr, path)


def test_unreadable_file(rr, tmp_path):
    """A missing or malformed file raises UncertaintyError."""
    with pytest.raises(UncertaintyError):
        load_spec(rr, tmp_path / "missing.toml")
    with pytest.raises(UncertaintyError):
        load_spec(rr, write(tmp_path, "[parameters\n"))
