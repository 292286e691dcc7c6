"""Tests of rbctrl.polytope.vertex: the error-dynamics model of one vertex, Eq. (13)."""

from __future__ import annotations

import numpy as np

from rbctrl.polytope.vertex import error_model


def test_error_model_structure():
    """A vertex has A = [[0, I], [0, 0]], B = [0; η] and B1 = [0; φ] (Eq. 13)."""
    eta, phi = np.array([[1.0, 0.1], [0.2, 0.9]]), np.array([[40.0, -3.0], [-3.0, 70.0]])
    v = error_model(eta, phi)
    np.testing.assert_array_equal(
        v.A, np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 4))]])
    )
    np.testing.assert_array_equal(v.B[:2], 0)
    np.testing.assert_array_equal(v.eta, eta)
    np.testing.assert_array_equal(v.phi, phi)
    assert v.n == 2
