"""Tests of rbctrl.synthesis.weights: the performance output z = [diag(q) x; ρu]."""

import json

import numpy as np
import pytest

from rbctrl.errors import InvalidInputError
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS, Weights


@pytest.mark.parametrize(("rho", "q"), [(0.01, 1.0), (0.3, (1, 2, 3, 4, 5, 6)), (0.0, 2.0)])
def test_output_norm_is_the_weighted_sum(rho, q):
    """‖Cx + Du‖² equals Σ q_i² x_i² + ρ²‖u‖² for random x, u (n = 3)."""
    C, D = Weights(rho=rho, state_weight=q).matrices(3)
    rng = np.random.default_rng(0)
    x, u = rng.standard_normal(6), rng.standard_normal(3)
    qv = np.broadcast_to(np.asarray(q, float), (6,))
    expected = np.sum((qv * x) ** 2) + rho**2 * u @ u
    assert np.linalg.norm(C @ x + D @ u) ** 2 == pytest.approx(expected, rel=1e-12)
    assert C.shape == ((9 if rho > 0 else 6), 6) and D.shape == (C.shape[0], 3)


def test_to_dict_round_trips_through_json():
    """Weights rebuilt from their JSON form give the same (C, D)."""
    for w in (DEFAULT_WEIGHTS, Weights(rho=0.5, state_weight=(1.0, 2.0, 3.0, 4.0))):
        back = Weights(**json.loads(json.dumps(w.to_dict())))
        for a, b in zip(w.matrices(2), back.matrices(2)):
            np.testing.assert_array_equal(a, b)


def test_bad_weights_name_the_value():
    """A negative or non-finite ρ or a negative state weight raises InvalidInputError with it."""
    with pytest.raises(InvalidInputError, match="-1"):
        Weights(rho=-1)
    with pytest.raises(InvalidInputError, match="nan"):
        Weights(rho=float("nan"))
    with pytest.raises(InvalidInputError, match="-2"):
        Weights(state_weight=(1.0, -2.0))
