"""Tests of rbctrl.synthesis.regions: LMI pole regions of Chilali & Gahinet (1996)."""

import numpy as np
import pytest
import scipy.linalg as sla

from rbctrl.errors import InvalidInputError
from rbctrl.synthesis.regions import PoleRegion, in_region, region_blocks


def _lyap_certificate_exists(Acl, region):
    """Whether W = solution of a Lyapunov-type equation certifies the region (sufficient)."""
    W = sla.solve_continuous_lyapunov(Acl, -np.eye(Acl.shape[0]))
    return all(np.linalg.eigvalsh(b)[-1] < 0 for b in region_blocks(region, Acl @ W, W))


def test_validation_messages():
    """Invalid region parameters raise with the offending value in the message."""
    with pytest.raises(InvalidInputError, match="-1"):
        PoleRegion(alpha=-1)
    with pytest.raises(InvalidInputError, match="0.5"):
        PoleRegion(alpha=1.0, radius=0.5)
    with pytest.raises(InvalidInputError, match="1.5"):
        PoleRegion(damping=1.5)


def test_region_lmi_is_necessary():
    """No W ≻ 0 can satisfy the region LMI for a matrix with a pole outside (eigenvector test)."""
    region = PoleRegion(alpha=1.0, radius=10.0)
    Acl = np.diag([-0.5, -3.0])  # pole −0.5 violates Re s < −1
    rng = np.random.default_rng(0)
    for _ in range(50):
        L = rng.standard_normal((2, 2))
        W = L @ L.T + 1e-3 * np.eye(2)
        assert not all(np.linalg.eigvalsh(b)[-1] < 0 for b in region_blocks(region, Acl @ W, W))


def test_disk_and_sector_by_scalar_case():
    """For a scalar pole s and W = 1 the blocks reduce to Re s < −α, |s| < r, damping ≥ ζ."""
    region = PoleRegion(alpha=1.0, radius=5.0, damping=0.6)
    for s in (-2.0, -4.9, -1.5):
        A = np.array([[s]])
        assert all(np.linalg.eigvalsh(b)[-1] < 0 for b in region_blocks(region, A, np.eye(1)))
    # a complex pair with damping 0.5 < 0.6 fails the sector block
    wn, z = 3.0, 0.5
    A = np.array([[-z * wn, wn * np.sqrt(1 - z * z)], [-wn * np.sqrt(1 - z * z), -z * wn]])
    sector = region_blocks(region, A, np.eye(2))[2]
    assert np.linalg.eigvalsh(sector)[-1] >= 0
    assert not in_region(np.linalg.eigvals(A), region)


def test_in_region_matches_definition():
    """in_region accepts poles inside and rejects each boundary violation."""
    region = PoleRegion(alpha=1.0, radius=100.0, damping=0.5)
    assert in_region([-2.0, -50 + 10j, -50 - 10j], region)
    assert not in_region([-0.5], region)
    assert not in_region([-101.0], region)
    assert not in_region([-2 + 10j], region)
    assert _lyap_certificate_exists(np.diag([-2.0, -3.0]), PoleRegion(alpha=1.0, radius=100.0))
