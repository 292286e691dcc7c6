"""Shared cases of the λ-bound tests (certify/test_lambda_*, experiments/test_hold, test_pickup):
the RR gain, an RR payload spec and a stand-in bound."""

from __future__ import annotations

import numpy as np

from rbctrl.certify.lambda_bound import LambdaBound
from rbctrl.uncertainty.spec import load_spec

#: u = −Kx with K_p = 100 I, K_d = 20 I on the RR arm.
K_RR = np.hstack([100.0 * np.eye(2), 20.0 * np.eye(2)])
STATES = "[states]\nq = [[0.0, 3.14159265], [0.0, 3.14159265]]\nv = [[-1.0, 1.0], [-1.0, 1.0]]\n"


def rr_payload_spec(robot, tmp_path, payload="[0.0, 0.3]", masses=True):
    """An RR spec with a payload range and (``masses``) Table 1's link-mass σ."""
    text = "[parameters]\n"
    if masses:
        text += '"link1.mass" = { sigma_percent = 0.0653 }\n'
        text += '"link2.mass" = { sigma_percent = 0.0291 }\n'
    path = tmp_path / "spec.toml"
    path.write_text(text + STATES + f"[payload]\nmass = {payload}\n")
    return load_spec(robot, path)


def stand_in_bound(steady, peak) -> LambdaBound:
    """A two-joint :class:`LambdaBound` with the given per-joint steady and peak values."""
    return LambdaBound(
        per_joint_steady=np.array(steady),
        per_joint_peak=np.array(peak),
        lambda_max=np.ones(2),
        n_samples=1,
        method="test",
        margin=1.0,
        steady_friction=np.zeros(2),
        worst_q=np.zeros((2, 2)),
        n_corners=0,
    )
