"""H∞ norms of closed loops, computed independently of any LMI certificate.

Nothing here uses the LMI certificate: norms come from the Hamiltonian test of
Boyd, Balakrishnan & Kabamba (1989) with the quadratically convergent level-set
iteration of Boyd & Balakrishnan (1990) / Bruinsma & Steinbuch (1990).
Sign convention: x = [e; ė], u = −Kx, so :math:`A_{cl} = A - BK`, :math:`C_{cl} = C - DK`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["closed_loop", "frequency_gains", "hinf_norm", "hinf_peak"]


def frequency_gains(A, B, C, D, w) -> np.ndarray:
    """:math:`\\bar\\sigma(G(jω_k))`, :math:`G(s) = C(sI-A)^{-1}B + D`, at every ω_k [rad/s].

    One batched solve and one batched SVD over all frequencies (the same LAPACK calls as a
    loop over ω_k, so the same values). Returns shape ``np.shape(w)``.
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    w = np.asarray(w, dtype=float)
    flat = w.ravel()
    n = A.shape[0]
    lhs = 1j * flat[:, None, None] * np.eye(n) - A  # (k, n, n)
    G = C @ np.linalg.solve(lhs, np.broadcast_to(B, (flat.size,) + B.shape)) + D
    return np.linalg.svd(G, compute_uv=False)[:, 0].reshape(w.shape)


def hinf_norm(A, B, C, D, *, rtol: float = 1e-8) -> float:
    """H∞ norm :math:`\\sup_ω \\bar\\sigma(C(jωI-A)^{-1}B + D)` of a stable system.

    γ is a singular value of G(jω) iff jω is an eigenvalue of the Hamiltonian
    :math:`H(γ) = [[A + BR^{-1}D^TC, BR^{-1}B^T], [-C^T(I + DR^{-1}D^T)C, -(A + BR^{-1}D^TC)^T]]`,
    :math:`R = γ^2I - D^TD`. Starting from a lower bound, each step sets γ = (1+2 rtol)·γ_lb,
    reads the imaginary eigenvalues ω_i of H(γ) and raises γ_lb to the largest
    :math:`\\bar\\sigma(G(j(ω_i+ω_{i+1})/2))` (Boyd & Balakrishnan 1990); it stops when H(γ)
    has none. Returns ``inf`` if A has an eigenvalue with Re ≥ 0.
    """
    return hinf_peak(A, B, C, D, rtol=rtol)[0]


def hinf_peak(A, B, C, D, *, rtol: float = 1e-8) -> tuple[float, float]:
    """(:func:`hinf_norm`, ω [rad/s]): the norm and the frequency of its last lower bound,
    where :math:`\\bar\\sigma(G(jω))` is within ``rtol`` (relative, 2·rtol) of the norm
    (ω = nan for an unstable or zero system)."""
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    ev = np.linalg.eigvals(A)
    if np.any(ev.real >= -1e-12 * max(1.0, np.abs(ev).max())):
        return float("inf"), float("nan")
    cands = np.concatenate([[0.0], np.abs(ev.imag), np.abs(ev)])
    gains = frequency_gains(A, B, C, D, cands)
    at = int(np.argmax(gains))
    glb, peak = float(gains[at]), float(cands[at])
    dmax = float(np.linalg.svd(D, compute_uv=False)[0])
    if dmax > glb:
        glb, peak = dmax, float("inf")
    if glb == 0.0:
        return 0.0, float("nan")
    m = C.shape[0]
    nodirect = not D.any()
    for _ in range(100):
        g = (1.0 + 2.0 * rtol) * glb
        if nodirect:  # D = 0: R = γ²I, the same matrix without the inverse
            H = np.empty((2 * A.shape[0], 2 * A.shape[0]))
            k = A.shape[0]
            H[:k, :k] = A
            H[:k, k:] = (B @ B.T) / (g * g)
            H[k:, :k] = -(C.T @ C)
            H[k:, k:] = -A.T
        else:
            R = g * g * np.eye(D.shape[1]) - D.T @ D
            Ri = np.linalg.inv(R)
            Ah = A + B @ Ri @ D.T @ C
            H = np.block(
                [
                    [Ah, B @ Ri @ B.T],
                    [-C.T @ (np.eye(m) + D @ Ri @ D.T) @ C, -Ah.T],
                ]
            )
        lam = np.linalg.eigvals(H)
        tol = 1e-7 * max(1.0, np.abs(lam).max())
        w = np.sort(np.abs(lam[np.abs(lam.real) < tol].imag))
        w = np.unique(np.round(w, 12))
        if w.size == 0:
            return float(g), peak
        mids = w if w.size == 1 else 0.5 * (w[:-1] + w[1:])
        gains = frequency_gains(A, B, C, D, mids)
        at = int(np.argmax(gains))
        new = float(gains[at])
        if new <= glb * (1.0 + rtol):
            return float(g), peak
        glb, peak = new, float(mids[at])
    return float(glb), peak


def closed_loop(vertex, K, C, D) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A − BK, B1, C − DK, 0) for one vertex and the performance output z = Cx + Du."""
    K = np.asarray(K, dtype=float)
    return vertex.A - vertex.B @ K, vertex.B1, C - D @ K, np.zeros((C.shape[0], vertex.B1.shape[1]))
