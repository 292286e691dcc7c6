"""Tests of rbctrl.uncertainty.lhs: the Latin Hypercube of rbctrl's samplers."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.uncertainty.lhs import latin_hypercube, stream_generator

CASES = [(2, 1, 0), (10, 3, 0), (57, 14, 2**31), (1000, 20, 7), (5, 8, 12345)]


@pytest.mark.parametrize(("n", "d", "seed"), CASES)
@pytest.mark.parametrize("stream", [1, 2])
def test_matches_scipy_engine(n, d, seed, stream):
    """The points equal scipy's LatinHypercube draws from default_rng([seed, stream]) bit
    for bit (a second implementation of the same stream)."""
    qmc = pytest.importorskip("scipy.stats.qmc")
    engine = qmc.LatinHypercube(d=d, seed=np.random.default_rng([seed, stream]))
    assert np.array_equal(latin_hypercube(n, d, stream_generator(seed, stream)), engine.random(n))


@pytest.mark.parametrize(("n", "d", "seed"), CASES)
def test_one_point_per_cell(n, d, seed):
    """Every axis holds exactly one point in each cell ((i-1)/n, i/n] of width 1/n."""
    u = latin_hypercube(n, d, stream_generator(seed, 1))
    assert u.shape == (n, d)
    assert np.all((u > 0) & (u <= 1))
    for k in range(d):
        cells = np.ceil(u[:, k] * n).astype(int) - 1
        assert sorted(cells) == list(range(n))


def test_seed_reproducible_and_streams_differ():
    """The same (seed, stream) gives the same points; another stream or seed other points."""
    a = latin_hypercube(50, 4, stream_generator(3, 1))
    assert np.array_equal(a, latin_hypercube(50, 4, stream_generator(3, 1)))
    assert not np.array_equal(a, latin_hypercube(50, 4, stream_generator(3, 2)))
    assert not np.array_equal(a, latin_hypercube(50, 4, stream_generator(4, 1)))


def test_uniform_within_cells():
    """Within its cell a point is uniform: n·u − cell over many points has mean 1/2 and
    variance 1/12 (to 4 standard errors)."""
    n, d = 4000, 5
    u = latin_hypercube(n, d, stream_generator(0, 1))
    frac = (u * n - (np.ceil(u * n) - 1)).ravel()
    se = np.sqrt(1 / 12 / frac.size)
    assert abs(frac.mean() - 0.5) < 4 * se
    assert abs(frac.var() - 1 / 12) < 4 * np.sqrt(1 / 180 / frac.size)
