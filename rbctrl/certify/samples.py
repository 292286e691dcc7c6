"""Fresh-plant check of a designed gain: batched Hamiltonian tests over frozen-state models.

No decision here rests on the LMI certificate: they are those of
:func:`rbctrl.synthesis.norms.hinf_norm`, per plant, batched. The design's W may only prune
the search for the worst norm (a model its bounded-real inequality proves below the running
worst cannot be the worst); every number is the one without it.
Sign convention: x = [e; ė], u = −Kx, so :math:`A_{cl} = A - BK`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import InvalidInputError
from rbctrl.synthesis.cutting_plane import lmi_violations
from rbctrl.synthesis.norms import hinf_norm

__all__ = [
    "DEFAULT_PLANTS",
    "GRID_STATES",
    "SEARCH_BAND",
    "SEARCH_CAP",
    "SEARCH_TOP",
    "SampleCheck",
    "check_plants",
    "check_samples",
    "independent_models",
    "plant_screen",
]

#: Fresh plants (independent parameter draws) of a design: with all within γ,
#: ε = 1 − 0.05^{1/299} = 0.997 % ≤ 1 % at 95 % confidence.
DEFAULT_PLANTS = 299
#: States per fresh plant (Latin Hypercube over the state box) at which it is judged.
GRID_STATES = 50
#: Plants whose grid norm reaches (1 − SEARCH_BAND)γ are searched locally over the states.
SEARCH_BAND = 0.1
#: The plants of largest grid norm searched locally whatever their level.
SEARCH_TOP = 3
#: At most this many plants within the band are searched (the closest to γ first).
SEARCH_CAP = 20


@dataclass(frozen=True)
class SampleCheck:
    """Fresh-plant check of a gain.

    Attributes:
        n: Number of samples: independent parameter draws (plants) when
            ``states_per_plant`` > 1, else frozen-state models.
        stable_fraction: Share of samples with Re λ(A − BK) < 0.
        within_gamma_fraction: Share with independent H∞ norm ≤ γ(1 + 1e-4).
        worst_norm: Largest H∞ norm over the samples (inf if one is unstable).
        max_real_pole: Largest real part of any closed-loop pole [1/s].
        states_per_plant: States at which each plant was judged (its worst counts).
        searched: Plants searched locally over the states from their worst grid state.
        search_evaluations: H∞ norm evaluations of that search.
    """

    n: int
    stable_fraction: float
    within_gamma_fraction: float
    worst_norm: float
    max_real_pole: float
    states_per_plant: int = 1
    searched: int = 0
    search_evaluations: int = 0

    def to_dict(self) -> dict:
        """JSON-able form (inf as the string "inf")."""
        return {k: (v if np.isfinite(v) else "inf") for k, v in self.__dict__.items()}


def _stable(ev: np.ndarray) -> np.ndarray:
    """Per row of eigenvalues, the stability test of :func:`hinf_norm`."""
    scale = np.maximum(1.0, np.abs(ev).max(axis=-1))
    return ev.real.max(axis=-1) < -1e-12 * scale


def _crosses(Acl: np.ndarray, B1: np.ndarray, CtC: np.ndarray, g: float) -> np.ndarray:
    """Per plant, whether the Hamiltonian of :func:`hinf_norm` at level g (D = 0) has an
    eigenvalue on the imaginary axis, i.e. whether ‖T_zw‖∞ ≥ g (same tolerance)."""
    P, N = Acl.shape[:2]
    H = np.empty((P, 2 * N, 2 * N))
    H[:, :N, :N] = Acl
    H[:, :N, N:] = B1 @ np.swapaxes(B1, 1, 2) / (g * g)
    H[:, N:, :N] = -CtC
    H[:, N:, N:] = -np.swapaxes(Acl, 1, 2)
    lam = np.linalg.eigvals(H)
    tol = 1e-7 * np.maximum(1.0, np.abs(lam).max(axis=1))
    return np.any(np.abs(lam.real) < tol[:, None], axis=1)


def _lower_bounds(Acl, B1, Ccl, ev) -> np.ndarray:
    """Per plant, max σ̄(G(jω)) over ω ∈ {0} ∪ |λ(A_cl)| (part of the start of :func:`hinf_norm`).

    A_cl = [[0, I], [−ηK_p, −ηK_d]] and B1 = [0; φ] (the error models of this module), so
    G(s) = (C_1 + sC_2)X(s) with X = (s²I + sηK_d + ηK_p)⁻¹φ, an n×n solve instead of a
    2n×2n one, and σ̄(G)² = λ_max(XᴴQ(ω)X), Q(ω) = (C_1 + jωC_2)ᴴ(C_1 + jωC_2). Each
    conjugate pair of λ gives one ω (the same |λ|).
    """
    P, N = Acl.shape[:2]
    n = N // 2
    # one ω per conjugate pair (eigvals returns them as exact conjugates), padded with 0
    keep = ev.imag >= 0
    cnt = keep.sum(axis=1)
    F = int(cnt.max()) + 1
    w = np.zeros((P, F))
    rows, cols = np.nonzero(keep)
    slot = np.arange(len(rows)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    w[rows, slot + 1] = np.abs(ev[rows, cols])
    s = 1j * w
    Kp, Kd = -Acl[:, n:, :n], -Acl[:, n:, n:]  # ηK_p, ηK_d
    L = (s * s)[:, :, None, None] * np.eye(n) + s[:, :, None, None] * Kd[:, None] + Kp[:, None]
    X = np.linalg.solve(L, np.broadcast_to(B1[:, None, n:], (P, F, n, B1.shape[2])))
    C1, C2 = Ccl[:, :n], Ccl[:, n:]
    Q = (
        C1.T @ C1
        + (w * w)[:, :, None, None] * (C2.T @ C2)
        + 1j * w[:, :, None, None] * (C1.T @ C2 - C2.T @ C1)
    )
    gram = np.swapaxes(X.conj(), -1, -2) @ Q @ X
    return np.sqrt(np.maximum(_row_top(gram), 0.0))


def _row_top(gram: np.ndarray) -> np.ndarray:
    """max_f λ_max(gram[p, f]) per row p of Hermitian PSD matrices (P, F, m, m), the value
    of one ``eigvalsh`` over all: tr ≥ λ_max, so each row's matrices are taken in
    decreasing trace and only those whose trace reaches the row's largest λ_max so far."""
    P, F = gram.shape[:2]
    trace = np.einsum("pfii->pf", gram).real
    order = np.argsort(-trace, axis=1, kind="stable")
    best = np.full(P, -np.inf)
    rows = np.arange(P)
    for r in range(F):
        f = order[:, r]
        need = np.flatnonzero(trace[rows, f] * (1.0 + 1e-9) + 1e-300 >= best)
        if not len(need):
            break
        top = np.linalg.eigvalsh(gram[need, f[need]])[:, -1]
        best[need] = np.maximum(best[need], top)
    return best


def check_samples(
    K, gamma: float, eta_samples, phi_samples, weights, *, progress=None, chunk: int = 250
) -> SampleCheck:
    """Check K on frozen-state models (η_i, φ_i) that did not build the polytope.

    The decisions are those of :func:`hinf_norm` per plant, batched: plant i is stable
    when every eigenvalue of :math:`A_{cl,i}` has Re < 0, and within γ when the
    Hamiltonian of :func:`hinf_norm` at the level γ(1 + 1e-4) has no eigenvalue on the
    imaginary axis (then σ̄(G_i(jω)) never reaches that level, since G_i(j∞) = 0: Boyd,
    Balakrishnan & Kabamba 1989). The worst norm is exact without a norm per plant: with
    lower bounds σ̄(G_i(jω)) at ω ∈ {0} ∪ |λ(A_cl,i)|, the plant
    with the largest bound gets :func:`hinf_norm`, ν; every plant whose Hamiltonian at
    ν(1 + 1e-7) has no imaginary eigenvalue has ‖T‖∞ < ν(1 + 1e-7) and drops out; of the
    rest the one with the largest bound gets its norm, ν rises, and so on until none is
    left (the worst norm to a relative 1e-7). Plants whose test at γ is undecided get
    :func:`hinf_norm` too, which decides them.

    Args:
        K: Gain, shape (n, 2n), u = −Kx.
        gamma: Claimed bound on the H∞ norm from w to z.
        eta_samples: η = M⁻¹M̂, shape (N, n, n).
        phi_samples: φ = M⁻¹, shape (N, n, n) [1/(kg·m²)].
        weights: Object with ``matrices(n) -> (C, D)`` (e.g.
            :class:`rbctrl.synthesis.weights.Weights`).
        progress: Called as ``progress(done, N)`` after each chunk of plants.
        chunk: Plants per batched eigenvalue call.
    """
    eta = np.asarray(eta_samples, dtype=float)
    phi = np.asarray(phi_samples, dtype=float)
    if eta.ndim != 3 or eta.shape != phi.shape or eta.shape[1] != eta.shape[2]:
        raise InvalidInputError(
            f"eta/phi samples must both have shape (N, n, n), got {eta.shape} and {phi.shape}",
            value=(eta.shape, phi.shape),
        )
    if eta.shape[0] == 0:
        return SampleCheck(0, 0.0, 0.0, 0.0, -np.inf)
    return _decide(K, gamma, eta, phi, weights, progress, chunk).summary


def _closed_loops(K, eta, phi, weights):
    """A − BK (N, 2n, 2n), B1 (N, 2n, n) of every model, C − DK and (C − DK)ᵀ(C − DK)."""
    N, n = eta.shape[:2]
    K = np.asarray(K, dtype=float)
    C, D = weights.matrices(n)
    Ccl = C - D @ K
    Acl = np.zeros((N, 2 * n, 2 * n))
    Acl[:, :n, n:] = np.eye(n)
    Acl[:, n:, :] = -(eta @ K)  # A − BK with B = [0; η]
    B1 = np.concatenate([np.zeros((N, n, n)), phi], axis=1)
    return Acl, B1, Ccl, Ccl.T @ Ccl


@dataclass(frozen=True)
class _Decided:
    """What :func:`_decide` found per model: stable, within γ(1 + 1e-4), the lower bound
    σ̄(G(jω)), ω ∈ {0} ∪ |λ(A_cl)| (−inf where unstable), the exact norms computed, and
    a level every model's norm is proven below (ν(1 + 1e-7) of the worst-norm search when
    every model is stable, else inf)."""

    summary: SampleCheck
    stable: np.ndarray
    within: np.ndarray
    lower: np.ndarray
    exact: dict
    below: float = float("inf")


def _below(K, W, eta, phi, weights, level: float) -> np.ndarray:
    """Per model, whether P = W proves ‖T_zw‖∞ < ``level`` (bounded real lemma, Boyd et al.
    1994 §7.2.3): A_cl W + W A_clᵀ + B1B1ᵀ/level² + W C_clᵀC_cl W ≺ 0 with W ≻ 0, shown by
    a Cholesky factor with the relative margin of
    :func:`rbctrl.synthesis.cutting_plane.lmi_violations` (or its eigenvalues beyond it)."""
    return lmi_violations(K, level, W, eta, phi, weights, screen=True) <= -1e-9


def _decide(K, gamma, eta, phi, weights, progress=None, chunk: int = 250, W=None) -> _Decided:
    """:func:`check_samples` on N ≥ 1 checked models, with its per-model findings.

    One eigenvalue call per chunk gives stability and the frequencies of the lower bounds.
    With every model stable, the worst norm ν comes first (module docstring of
    :func:`check_samples`): every model then has ‖T‖∞ < ν(1 + 1e-7), so when
    ν(1 + 1e-7) ≤ γ(1 + 1e-4) all are within γ without a Hamiltonian test at γ; otherwise
    (or with an unstable model) each stable model gets that test, as in :func:`hinf_norm`.
    A Lyapunov matrix ``W`` ≻ 0 (e.g. the design's) only prunes: a model it proves below
    the worst norm so far (:func:`_below`) cannot raise it and skips the Hamiltonian test;
    every norm and decision is still that of :func:`hinf_norm` or the Hamiltonian.
    """
    N, n = eta.shape[:2]
    if W is not None:
        W = np.asarray(W, dtype=float)
        if W.shape != (2 * n, 2 * n) or not np.linalg.eigvalsh(0.5 * (W + W.T))[0] > 0:
            W = None
    Acl, B1, Ccl, CtC = _closed_loops(K, eta, phi, weights)
    level = float(gamma) * (1 + 1e-4)
    stable = np.zeros(N, dtype=bool)
    lower = np.full(N, -np.inf)
    maxre = -np.inf
    exact: dict[int, float] = {}

    def norm(i: int) -> float:
        if i not in exact:
            exact[i] = hinf_norm(Acl[i], B1[i], Ccl, np.zeros((Ccl.shape[0], n)))
        return exact[i]

    for lo in range(0, N, max(1, int(chunk))):
        sl = slice(lo, min(lo + int(chunk), N))
        ev = np.linalg.eigvals(Acl[sl])
        maxre = max(maxre, float(ev.real.max()))
        st = _stable(ev)
        stable[sl] = st
        idx = np.arange(sl.start, sl.stop)[st]
        if len(idx):
            lower[idx] = _lower_bounds(Acl[idx], B1[idx], Ccl, ev[st])
        if progress is not None:
            progress(sl.stop, N)
    within = np.zeros(N, dtype=bool)
    if not stable.all():
        worst = float("inf")
    else:
        top = int(np.argmax(lower))
        worst = norm(top)
        cand = np.delete(np.arange(N), top)
        if W is not None and len(cand):  # those W proves below it cannot raise it
            cand = cand[~_below(K, W, eta[cand], phi[cand], weights, worst * (1 + 1e-7))]
        while len(cand):  # keep the plants that may exceed the worst norm so far
            cand = cand[_crosses(Acl[cand], B1[cand], CtC, worst * (1 + 1e-7))]
            if len(cand):
                j = int(cand[np.argmax(lower[cand])])
                worst = max(worst, norm(j))
                cand = cand[cand != j]
        if worst * (1 + 1e-7) <= level:  # every model is below the worst norm found
            within[:] = True
    if not within.all():
        idx = np.flatnonzero(stable)
        if len(idx):
            fails = _crosses(Acl[idx], B1[idx], CtC, level)
            within[idx[~fails]] = True
            for i in idx[fails]:  # the test at γ(1 + 1e-4) is undecided: the norm decides
                within[i] = norm(int(i)) <= level
    summary = SampleCheck(
        n=N,
        stable_fraction=float(stable.mean()),
        within_gamma_fraction=float(within.mean()),
        worst_norm=float(worst),
        max_real_pole=maxre,
    )
    bound = float(worst) * (1 + 1e-7) if np.isfinite(worst) else float("inf")
    return _Decided(summary, stable, within, lower, exact, bound)


def independent_models(sample, robot, spec, count: int, seed: int, *, batch: int = 100):
    """``count`` (η, φ) of independent (parameter draw, state) pairs: shape (count, n, n) each.

    ``sample`` is :func:`rbctrl.uncertainty.sampling.sample_error_models`; each batch of
    ``batch`` pairs is the diagonal (draw i at state i) of one call with its own seed, so
    no draw is reused at a second state and no state for a second draw (the batches are
    independent; within a batch the pairs are Latin-Hypercube stratified).
    """
    etas, phis, done, b = [], [], 0, 0
    m = max(2, int(batch))
    while done < int(count):
        s = sample(robot, spec, m, m, seed=int(seed) * 100_003 + b)
        n = s.eta.shape[-1]
        i = np.arange(m)
        etas.append(s.eta.reshape(m, m, n, n)[i, i])
        phis.append(s.phi.reshape(m, m, n, n)[i, i])
        done += m
        b += 1
    return np.concatenate(etas)[:count], np.concatenate(phis)[:count]


def check_plants(
    K,
    gamma: float,
    samples,
    weights,
    *,
    progress=None,
    search=None,
    band: float = SEARCH_BAND,
    top: int = SEARCH_TOP,
    cap: int = SEARCH_CAP,
    lyapunov=None,
) -> SampleCheck:
    """Each independent parameter draw of ``samples`` judged at its worst state.

    ``samples`` crosses N parameter draws with S states (state-major,
    :class:`rbctrl.uncertainty.sampling.ErrorModelSamples`); plant k is stable when it is
    at all S states and within γ when its H∞ norm is ≤ γ(1 + 1e-4) at all S states (the
    decisions of :func:`check_samples`, per model). N, the count in every ε, is the
    number of draws, not N·S: the S models of one draw are not independent.

    The grid can only under-estimate a plant's maximum over the state box. With
    ``search`` (``search(k, s) -> (norm, evaluations)``: plant k's largest norm found by a
    local search from state s, e.g. :func:`rbctrl.certify.state_search.state_search`),
    the stable plants whose grid norm reaches (1 − ``band``)γ (at most ``cap`` of them, the
    largest grid lower bounds first), and the ``top`` plants of largest grid lower bound
    whatever their level, are searched from their worst grid state; a plant whose
    search exceeds γ(1 + 1e-4) is no longer within γ, and the worst norm is the largest
    found. The result counts the searched plants. ``lyapunov`` (e.g. the design's W) only
    prunes the worst-norm search (:func:`_decide`); the numbers are the same without it.
    """
    N, S = samples.n_parameter_samples, samples.n_state_samples
    bar = None
    if progress is not None:  # one call per state's block of N models, as the bar expects

        def bar(done, total):
            progress(min(S, done // N), S)

    # One pass over the N·S models (state-major): the per-model decisions of
    # check_samples, each draw stable / within γ when it is at all its S states.
    found = _decide(K, gamma, samples.eta, samples.phi, weights, bar, chunk=N, W=lyapunov)
    full = found.summary
    stable = found.stable.reshape(S, N).all(axis=0)
    within = (found.within & found.stable).reshape(S, N).all(axis=0)
    worst = float(full.worst_norm)
    searched = evaluations = 0
    if search is not None and stable.all():
        level = float(gamma) * (1 + 1e-4)
        reach, lower, state = _screen(
            K, (1.0 - float(band)) * float(gamma), samples, weights, found
        )
        order = np.argsort(-lower, kind="stable")  # the plants closest to γ first
        close = order[reach[order]][: int(cap)]
        for k in sorted(set(close.tolist()) | set(order[: int(top)].tolist())):
            found_k, count = search(int(k), int(state[k]))
            searched, evaluations = searched + 1, evaluations + int(count)
            within[k] &= found_k <= level
            worst = max(worst, float(found_k))
    return SampleCheck(
        n=N,
        stable_fraction=float(stable.mean()),
        within_gamma_fraction=float((within & stable).mean()),
        worst_norm=worst,
        max_real_pole=float(full.max_real_pole),
        states_per_plant=S,
        searched=searched,
        search_evaluations=evaluations,
    )


def plant_screen(K, level: float, samples, weights) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per fresh plant of ``samples`` (N draws × S states): whether some state reaches
    ``level``, a lower bound on its norm, and the state where that bound is largest.

    Batched: the lower bounds σ̄(G(jω)), ω ∈ {0} ∪ |λ(A_cl)| of :func:`check_samples`; a
    plant whose bound reaches ``level`` at some state reaches it (σ̄(G(jω)) ≤ ‖T‖∞); the
    others get the Hamiltonian test of :func:`check_samples` at ``level`` at every state
    (an unstable model counts as reaching it).

    Returns:
        ``reach`` (N,) bool, ``lower`` (N,), ``state`` (N,) int index into ``samples.q``.
    """
    found = _decide_lower(K, samples.eta, samples.phi, weights, samples.n_parameter_samples)
    return _screen(K, level, samples, weights, found)


def _decide_lower(K, eta, phi, weights, chunk: int) -> _Decided:
    """Stability and lower bounds of every model (no norms): :func:`_decide`'s first pass."""
    N = len(eta)
    Acl, B1, Ccl, _ = _closed_loops(K, eta, phi, weights)
    stable = np.zeros(N, dtype=bool)
    lower = np.full(N, -np.inf)
    for lo in range(0, N, max(1, int(chunk))):
        sl = slice(lo, min(lo + int(chunk), N))
        ev = np.linalg.eigvals(Acl[sl])
        st = _stable(ev)
        stable[sl] = st
        idx = np.arange(sl.start, sl.stop)[st]
        if len(idx):
            lower[idx] = _lower_bounds(Acl[idx], B1[idx], Ccl, ev[st])
    summary = SampleCheck(N, float(stable.mean()), 0.0, float("nan"), float("nan"))
    return _Decided(summary, stable, np.zeros(N, dtype=bool), lower, {})


def _screen(K, level: float, samples, weights, found: _Decided):
    """:func:`plant_screen` from the per-model findings of :func:`_decide`."""
    N, S = samples.n_parameter_samples, samples.n_state_samples
    stable = found.stable.reshape(S, N)
    lower = np.where(stable, found.lower.reshape(S, N), np.inf)
    reach = np.asarray(~stable.all(axis=0) | (lower >= float(level)).any(axis=0))
    for i, v in found.exact.items():  # a norm already computed decides its plant
        reach[i % N] |= v >= float(level)
    rest = np.flatnonzero(~reach)
    if found.below <= float(level):  # every norm is proven below the level: none reaches it
        rest = rest[:0]
    if len(rest):  # the Hamiltonian test at the level, for every state of those plants
        idx = (np.arange(S)[:, None] * N + rest[None, :]).ravel()
        Acl, B1, _, CtC = _closed_loops(K, samples.eta[idx], samples.phi[idx], weights)
        hit = _crosses(Acl, B1, CtC, float(level)).reshape(S, len(rest)).any(axis=0)
        reach[rest] = hit
    return reach, lower.max(axis=0), lower.argmax(axis=0)
