"""Latin-Hypercube samples of the unit cube (McKay, Beckman & Conover 1979).

n points in d dimensions: each axis is cut into n cells of width 1/n and every cell of every
axis holds exactly one point,

.. math:: u_{ik} = \\frac{π_k(i) + 1 - v_{ik}}{n}, \\qquad v_{ik} \\sim U[0, 1),

with π_k an independent random permutation of 0, …, n − 1 per axis k ("scrambled": uniform
within the cell, not its centre).

The draws are those of ``scipy.stats.qmc.LatinHypercube(d, rng=np.random.default_rng(
[seed, stream])).random(n)`` (scipy ≥ 1.10, no optimisation): scipy spawns a child of the
generator's seed sequence and draws all v first, then one permutation per axis; the same
calls are made here in the same order, so the seeded results of rbctrl are those it gave
with scipy's engine (the tests compare the two), without importing ``scipy.stats``
(~0.7 s of every command that samples).
"""

from __future__ import annotations

import numpy as np

__all__ = ["latin_hypercube", "stream_generator"]


def stream_generator(seed: int, stream: int) -> np.random.Generator:
    """The generator of one stream of a seeded run: the first child of
    ``SeedSequence([seed, stream])`` (as scipy's engine spawns it from
    ``default_rng([seed, stream])``)."""
    return np.random.default_rng(np.random.SeedSequence([seed, stream]).spawn(1)[0])


def latin_hypercube(n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    """n stratified points in (0, 1]^d, shape (n, d): one point per cell 1/n of each axis.

    Args:
        n: Number of points (≥ 0).
        d: Dimension (≥ 0).
        rng: Source of the draws: n·d uniforms, then one permutation of 0..n−1 per axis.
    """
    v = rng.uniform(size=(n, d))
    cells = np.empty((n, d), dtype=np.int64)
    for k in range(d):
        cells[:, k] = rng.permutation(n)
    return (cells + 1 - v) / n
