"""Cutting planes: grow the polytope by the sampled models that violate the certificate.

A reduced polytope (the PCA box of :mod:`rbctrl.polytope.build`) need not contain every sampled
model (η_s, φ_s). The certificate of :func:`rbctrl.synthesis.lmi.synthesize` is Eq. (35) with a
common W; divided by μ it reads, per model, with :math:`A_{cl} = A - B_sK`,
:math:`C_{cl} = C - DK` and, after a Schur complement on the −I block,

.. math::
    H_s = A_{cl}W + WA_{cl}^T + γ^{-2} B_{1s}B_{1s}^T + W C_{cl}^T C_{cl} W \\preceq 0,

which implies ‖T_zw‖∞ ≤ γ for that model (bounded real lemma; Boyd et al. (1994), *Linear
Matrix Inequalities in System and Control Theory*, §7.2.3). Kelley's (1960) cutting-plane
idea, as in scenario approaches to robust control (Calafiore & Campi 2006): solve on the
vertices, evaluate H_s at every sample (one batched ``eigvalsh`` of 2n×2n matrices), add
the most violated samples as vertices and re-solve, until every sample satisfies the LMI
or a round limit is reached. "Within γ" then holds for the build samples by construction;
independent fresh samples are certified by :func:`rbctrl.certify.samples.check_samples`.

Its effect on UR5 and Panda designs is recorded in ``benchmarks/MEASUREMENTS.md``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np

from rbctrl.core.progress import Progress
from rbctrl.core.threads import single_blas_thread
from rbctrl.errors import InvalidInputError
from rbctrl.polytope.build import Vertex, error_model
from rbctrl.synthesis._block_store import reuse_blocks
from rbctrl.synthesis.lmi import synthesize
from rbctrl.synthesis.result import SynthesisResult
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS

__all__ = ["CutSynthesisResult", "lmi_violations", "synthesize_with_cuts"]

#: Relative LMI tolerance below which a sample counts as satisfying the certificate.
CUT_TOL = 1e-7
_CHUNK = 4096
#: Relative margin δ of the Cholesky screen of :func:`lmi_violations`.
_SCREEN = 1e-9


@dataclass(frozen=True)
class CutSynthesisResult(SynthesisResult):
    """A :class:`~rbctrl.synthesis.result.SynthesisResult` on the vertices plus the cuts.

    Attributes:
        rounds: Re-solves after the first solve (0: the vertices sufficed).
        cut_indices: Per round, the indices of the samples added as vertices.
        sample_fraction: Final share of the given samples with :math:`H_s \\preceq 0`.
        worst_violation: Final largest relative violation λ_max(H_s)/‖H_s‖ (≤ 0: none; an
            upper bound where the Cholesky screen of :func:`lmi_violations` decided).
        history: Per solve, (vertices, γ, sample_fraction, solve wall time [s]).
        total_time: Wall time of all solves and checks [s].
    """

    rounds: int = 0
    cut_indices: tuple[tuple[int, ...], ...] = ()
    sample_fraction: float = 1.0
    worst_violation: float = 0.0
    history: tuple[tuple[int, float, float, float], ...] = ()
    total_time: float = 0.0

    def to_dict(self) -> dict:
        """JSON-able form: the synthesis result's keys plus the cutting-plane record."""
        out = super().to_dict()
        out.update(
            rounds=self.rounds,
            cut_indices=[list(c) for c in self.cut_indices],
            sample_fraction=self.sample_fraction,
            worst_violation=self.worst_violation,
            history=[list(h) for h in self.history],
            total_time=self.total_time,
        )
        return out


@single_blas_thread
def lmi_violations(
    K, gamma: float, W, eta_samples, phi_samples, weights=DEFAULT_WEIGHTS, *, screen=False
):
    """Relative violation λ_max(H_s)/max|λ(H_s)| of the certificate at every sample.

    With ``screen=True`` a sample whose −H_s − δ‖H_s‖_F I (δ = :data:`_SCREEN`) has a
    Cholesky factor is proved to satisfy the LMI with λ_max(H_s)/max|λ(H_s)| < −δ, and
    −δ is returned for it (an upper bound of its violation) without its eigenvalues;
    only the others get ``eigvalsh``. Whether a violation exceeds a tolerance ≥ −δ is
    decided exactly as without screening.

    Args:
        K: Gain, shape (n, 2n), u = −Kx.
        gamma: The bound γ of the design.
        W: The design's W (``SynthesisResult.W``), shape (2n, 2n).
        eta_samples, phi_samples: η_s and φ_s, shape (N, n, n) each.
        weights: Object with ``matrices(n) -> (C, D)``.

    Returns:
        Shape (N,); ≤ 0 where the sample satisfies the LMI with this W.
    """
    eta = np.asarray(eta_samples, dtype=float)
    phi = np.asarray(phi_samples, dtype=float)
    K, W = np.asarray(K, dtype=float), np.asarray(W, dtype=float)
    n = K.shape[0]
    if eta.ndim != 3 or eta.shape != phi.shape or eta.shape[1:] != (n, n):
        raise InvalidInputError(
            f"eta/phi samples must have shape (N, {n}, {n}), got {eta.shape} and {phi.shape}",
            value=(eta.shape, phi.shape),
        )
    C, D = weights.matrices(n)
    CW = (C - D @ K) @ W
    # A W = [W_lower; 0], so H_s = H_c − [0; ηKW] − [0; ηKW]ᵀ + [0 0; 0 φφᵀ/γ²] with the
    # constant H_c = A W + (A W)ᵀ + (CW)ᵀCW: one product per sample, written in place.
    Hc = CW.T @ CW
    Hc[:n] += W[n:]
    Hc[:, :n] += W[n:].T
    KW = K @ W
    eye = np.eye(2 * n)
    out = np.empty(len(eta))
    for lo in range(0, len(eta), _CHUNK):
        e, p = eta[lo : lo + _CHUNK], phi[lo : lo + _CHUNK]
        E = e @ KW  # (m, n, 2n)
        H = np.empty((len(e), 2 * n, 2 * n))
        H[:] = Hc
        H[:, n:] -= E
        H[:, :, n:] -= np.swapaxes(E, 1, 2)
        H[:, n:, n:] += (p @ np.swapaxes(p, 1, 2)) / gamma**2
        res = np.empty(len(H))
        todo = np.arange(len(H))
        if screen:
            # −H − δ‖H‖_F I ≻ 0 proves λ_max(H) < −δ‖H‖_F ≤ −δ max|λ(H)|
            fro = np.sqrt(np.einsum("kij,kij->k", H, H))
            shifted = np.negative(H)
            shifted -= (_SCREEN * fro)[:, None, None] * eye
            ok = _positive_definite(shifted)
            res[ok] = -_SCREEN
            todo = np.flatnonzero(~ok)
        if len(todo):
            lam = np.linalg.eigvalsh(H[todo])
            res[todo] = lam[:, -1] / np.maximum(np.abs(lam).max(axis=1), 1e-300)
        out[lo : lo + _CHUNK] = res
    return out


def _positive_definite(S: np.ndarray) -> np.ndarray:
    """Per matrix of a stack, whether its Cholesky factorisation succeeds (LAPACK potrf).

    NumPy's public ``cholesky`` raises for the whole stack when one matrix fails; its
    gufunc returns NaN factors for that one instead. Without it, ``eigvalsh`` decides.
    """
    gufunc = getattr(getattr(np.linalg, "_umath_linalg", None), "cholesky_lo", None)
    if gufunc is None:  # pragma: no cover - NumPy without the gufunc
        return np.linalg.eigvalsh(S)[:, 0] > 0
    with np.errstate(invalid="ignore"):
        L = gufunc(S, signature="d->d")
    return np.isfinite(L).all(axis=(1, 2))


def _pick(fresh: np.ndarray, viol: np.ndarray, groups, k: int) -> np.ndarray:
    """The k most violated of ``fresh``, at most one per group label when given."""
    order = fresh[np.argsort(viol[fresh], kind="stable")[::-1]]
    if groups is None:
        return order[:k]
    _, first = np.unique(groups[order], return_index=True)
    return order[np.sort(first)][:k]


@single_blas_thread
def synthesize_with_cuts(
    vertices: Sequence[Vertex],
    eta_samples,
    phi_samples,
    *,
    max_rounds: int = 6,
    cuts_per_round: int = 4,
    tol: float = CUT_TOL,
    progress: bool | None = None,
    groups=None,
    **synthesize_kwargs,
) -> CutSynthesisResult:
    """Synthesise on the vertices, then add violating samples as vertices and re-solve.

    Args:
        vertices: Initial vertices (e.g. ``build_polytope(samples).vertices``).
        eta_samples, phi_samples: The models that built the polytope, shape (N, n, n).
        max_rounds: Re-solves at most (0: check only).
        cuts_per_round: Samples added per round, the most violated first.
        tol: A sample satisfies the LMI when its relative violation is ≤ tol.
        progress: A bar over the rounds on stderr (``None``: only on a terminal).
        groups: Optional label per sample (e.g. its state index): a round adds at most one
            sample per label, the most violated, so that the cuts are not near-copies of
            one model (the violations of a state's parameter draws are alike).
        **synthesize_kwargs: Passed to :func:`rbctrl.synthesis.lmi.synthesize` (region,
            weights, mode, solver, k_bound, region_vertices, ...).

    Returns:
        The last design, with ``rounds``, ``cut_indices``, ``sample_fraction`` (share of
        samples satisfying the LMI), ``worst_violation`` and the per-solve ``history``.

    Raises:
        InvalidInputError: Bad sample shapes or round/cut counts.
        InfeasibleError, SolverError: As :func:`rbctrl.synthesis.lmi.synthesize`.
    """
    if int(max_rounds) < 0 or int(cuts_per_round) < 1:
        raise InvalidInputError(
            f"need max_rounds >= 0 and cuts_per_round >= 1, got {max_rounds}, {cuts_per_round}",
            value=(max_rounds, cuts_per_round),
        )
    eta = np.asarray(eta_samples, dtype=float)
    phi = np.asarray(phi_samples, dtype=float)
    if groups is not None:
        groups = np.asarray(groups)
        if groups.shape != (len(eta),):
            raise InvalidInputError(
                f"groups must have one label per sample ({len(eta)}), got {groups.shape}",
                value=groups.shape,
            )
    t0 = time.perf_counter()
    vs = list(vertices)
    cuts: list[tuple[int, ...]] = []
    added: list[int] = []
    history: list = []
    bar = Progress("cutting-plane rounds", enabled=progress, unit="round")
    with reuse_blocks():  # each round re-solves with the earlier vertices' blocks
        res, viol, frac, rounds = _rounds(
            vs,
            eta,
            phi,
            max_rounds,
            cuts_per_round,
            tol,
            groups,
            bar,
            cuts,
            added,
            history,
            synthesize_kwargs,
        )
    bar.close()
    base = {f.name: getattr(res, f.name) for f in fields(SynthesisResult)}
    return CutSynthesisResult(
        **base,
        rounds=rounds,
        cut_indices=tuple(cuts),
        sample_fraction=frac,
        worst_violation=float(viol.max()) if len(viol) else 0.0,
        history=tuple(history),
        total_time=time.perf_counter() - t0,
    )


def _rounds(vs, eta, phi, max_rounds, cuts_per_round, tol, groups, bar, cuts, added, history, kw):
    """The rounds of :func:`synthesize_with_cuts` (``vs``, ``cuts``, ``added``, ``history``
    grow in place): (last result, its violations, sample fraction, rounds)."""
    rounds = 0
    while True:
        ts = time.perf_counter()
        res = synthesize(vs, **kw)
        viol = lmi_violations(res.K, res.gamma, res.W, eta, phi, res.weights, screen=True)
        bad = np.flatnonzero(viol > tol)
        frac = 1.0 - len(bad) / max(1, len(viol))
        history.append((len(vs), res.gamma, frac, time.perf_counter() - ts))
        fresh = np.setdiff1d(bad, np.array(added, dtype=int))  # a vertex already: round-off
        bar(rounds + 1, max_rounds + 1, gamma=f"{res.gamma:.4g}", inside=f"{frac:.3f}")
        if len(fresh) == 0 or rounds >= max_rounds:
            break
        pick = _pick(fresh, viol, groups, cuts_per_round)
        added += [int(i) for i in pick]
        cuts.append(tuple(int(i) for i in pick))
        vs += [error_model(eta[i], 0.5 * (phi[i] + phi[i].T)) for i in pick]
        rounds += 1
    return res, viol, frac, rounds
