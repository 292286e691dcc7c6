"""Robust H∞ state feedback over a norm-bounded (ellipsoidal) set of error models.

The set of :class:`rbctrl.polytope.ellipsoid.EllipsoidSet` is
:math:`B(ξ) = B_0 + \\sum_k ξ_k [0; η_k]`, :math:`B_1(ξ) = B_{10} + \\sum_k ξ_k [0; φ_k]`,
‖ξ‖₂ ≤ 1 (A = [[0, I], [0, 0]] is fixed). With v = [u; w] the perturbation is
:math:`\\sum_k ξ_k [0; η_k\\ φ_k] v = HΔE` with :math:`H = [0; N_1 \\cdots N_r]`,
:math:`N_k = [η_k\\ φ_k]`, :math:`Δ = ξ ⊗ I_{2n}` (‖Δ‖ = ‖ξ‖ ≤ 1) and E selecting v, the
norm-bounded form of Xie & de Souza (1992), *Robust H∞ control for linear systems with
norm-bounded time-varying uncertainty*, IEEE TAC 37(8), uncertainty in both B and B₁.

With W̃ = μW, Z̃ = KW̃, μ = γ² (as in :mod:`rbctrl.synthesis.lmi`; u = −Kx) the bounded real
lemma reads, for every Δ, in the order [x; w; e; z],

.. math::
    \\begin{bmatrix} AW̃ + W̃A^T - B_0Z̃ - Z̃^TB_0^T & B_{10} & \\cdot & (CW̃ - DZ̃)^T \\\\
    B_{10}^T & -I & \\cdot & 0 \\\\ \\cdot & \\cdot & \\cdot & \\cdot \\\\
    CW̃ - DZ̃ & 0 & 0 & -μI \\end{bmatrix} + \\mathrm{sym}(\\mathbf{H} Δ \\mathbf{E}) \\prec 0,
    \\quad \\mathbf{H} = [H; 0; 0],\\ \\mathbf{E} = [-E_u Z̃,\\ E_w,\\ 0],

and by Petersen's (1987) lemma it holds for all ‖Δ‖ ≤ 1 if some ε > 0 gives
:math:`F_0 + ε\\mathbf{H}\\mathbf{H}^T + ε^{-1}\\mathbf{E}^T\\mathbf{E} \\prec 0`, a Schur
complement away from an LMI in (W̃, Z̃, μ, ε) with an e-block of size 2n: the LMI stays
(7n + ...)-sized however many directions r the set has (HHᵀ = [0, 0; 0, Σ N_kN_kᵀ] is
2n×2n). ``multipliers=2`` gives the η part and the φ part their own ε (Δ read as two
independent blocks; never worse than one, since ε_η = ε_φ is allowed). The pole region
of Chilali & Gahinet (1996) is made robust the same way, one multiplier per region block
(M = UΣVᵀ: M ⊗ (H_ηΔZ̃) = (U√Σ ⊗ H_η)(I ⊗ Δ)(√ΣVᵀ ⊗ Z̃)).

``multipliers="full"`` replaces the scalar by a D-scaling of the repeated block
Δ = ξ ⊗ I_{2n}: S ≻ 0 (2n×2n) commutes with it, (I_r ⊗ S^{1/2})Δ = ΔS^{1/2}, so
:math:`\\mathrm{sym}(\\mathbf{H}Δ\\mathbf{E}) \\preceq \\mathbf{H}(I_r ⊗ S)\\mathbf{H}^T +
\\mathbf{E}^TS^{-1}\\mathbf{E}` (Young, ΔᵀΔ = ‖ξ‖²I ⪯ I), with
:math:`\\mathbf{H}(I_r ⊗ S)\\mathbf{H}^T = \\sum_k N_kSN_k^T` (Packard & Doyle 1993, D-scales);
S = diag(ε_ηI, ε_φI) is the two-multiplier case, so it is never worse.

A set with ``centers`` (:class:`rbctrl.polytope.hybrid.HybridSet`: the corners of a box,
each with the same residual ellipsoid around it) gets one H∞ block and one set of region
blocks per centre, each with its own multipliers and the shared W̃, Z̃, μ. That certifies
the hull of the corner ellipsoids: the Schur-form block is affine in the centre (B₀, B₁₀)
and in the multipliers jointly (H and E do not depend on the centre), so Σλ_i times the
corner blocks is the block at the centre Σλ_i c_i with the multipliers Σλ_iS_i.

What the certificate says: one W for every (η, φ) of the set, so the bound holds for
*time-varying* ξ(t) within the set too (quadratic performance: V = xᵀW⁻¹x gives
:math:`\\int\\|z\\|^2 \\le γ^2\\int\\|w\\|^2` for x(0) = 0 and any measurable ξ(t), ‖ξ(t)‖ ≤ 1).
A robot's (η, φ) vary with the state q(t); the bound covers that variation as long as
(η, φ)(q(t)) stays in the set. It does not cover λ (Eq. 14) nor what the error model leaves out.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from rbctrl.core.threads import single_blas_thread
from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.synthesis import _sdp
from rbctrl.synthesis._program import certified_mu
from rbctrl.synthesis.norms import closed_loop, hinf_norm
from rbctrl.synthesis.problem import (
    DEFAULT_REGION,
    LMI_TOL,
    MU_REPAIR_RTOL,
    REGION_MARGIN,
    TIME_LIMIT,
)
from rbctrl.synthesis.regions import PoleRegion, region_terms, region_violation
from rbctrl.synthesis.result import HINF_RTOL, SynthesisResult
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS, Weights

__all__ = ["NormBoundedResult", "build_norm_bounded", "synthesize_norm_bounded"]

_CHAIN = ("IPM", "CLARABEL", "SCS")


@dataclass(frozen=True)
class NormBoundedResult(SynthesisResult):
    """A design certified over an ellipsoidal set (the ``vertices`` are its check models).

    Attributes:
        multipliers: S-procedure multipliers of the H∞ block (1, 2 or "full").
        epsilon: Their values.
        n_directions: r, the dimension of ξ.
    """

    multipliers: int | str = 1
    epsilon: tuple[float, ...] = ()
    n_directions: int = 0

    def to_dict(self) -> dict:
        """The synthesis result's keys plus the multipliers."""
        out = super().to_dict()
        out.update(
            multipliers=self.multipliers,
            epsilon=list(self.epsilon),
            n_directions=self.n_directions,
        )
        return out


def _factor(G: np.ndarray) -> np.ndarray:
    """F with FFᵀ = G for a symmetric G ⪰ 0 (eigen-factor, tiny negatives clipped)."""
    lam, V = np.linalg.eigh(0.5 * (G + G.T))
    return V * np.sqrt(np.maximum(lam, 0.0))


def build_norm_bounded(uset, region, C, D, s_w: float, multipliers: int | str = 1):
    """The LMI program (min μ) of the module docstring, in the term form of the IPM.

    Variables W̃ (2n sym), Z̃ (n×2n), μ, one ε per multiplier of the H∞ block ("eps0",
    "eps1") and one per region block ("epsr{j}"). Blocks "W>0", "hinf[0]" (z last, so that
    :func:`rbctrl.synthesis._program.certified_mu` applies with N = 5n), "eps>0", and
    "region{j}".
    """
    n = uset.n
    N = 2 * n
    centers = tuple(getattr(uset, "centers", (uset.center,)))
    eta_k, phi_k = uset.directions[:, 0], uset.directions[:, 1] / s_w
    G_eta = np.einsum("kij,klj->il", eta_k, eta_k)
    G_phi = np.einsum("kij,klj->il", phi_k, phi_k)
    block = getattr(uset, "block", None)
    # A full block FΔ commutes with scalars only: one multiplier (F, w's scale φ_s/s_w).
    n_eps = 1 if block is not None else {1: 1, 2: 2, "full": 0}[multipliers]
    if block is not None:
        right = getattr(uset, "block_right", None)
        right = np.eye(N) if right is None else np.asarray(right, dtype=float)
        block = (np.asarray(block[0], dtype=float), float(block[1]) / s_w, right)
    stack = None
    if n_eps == 0:  # [N_1 ... N_r] permuted so that H(I_r ⊗ S)Hᵀ = L(S ⊗ I_r)Lᵀ
        Nk = np.concatenate([eta_k, phi_k], axis=2)  # (r, n, 2n)
        stack = Nk.transpose(1, 2, 0).reshape(n, -1)
        stack = stack / max(float(np.linalg.norm(stack, 2)), 1e-300)
    chars = [] if region is None else region.characteristic(REGION_MARGIN)
    variables = [("W", (N, N), True), ("Z", (n, N), False), ("mu", (1, 1), False)]
    for c in range(len(centers)):
        variables += [(_eps_name("eps", i, c), (1, 1), False) for i in range(n_eps)]
        if n_eps == 0:
            variables.append((_eps_name("S", 0, c), (N, N), True))
        variables += [(_eps_name("epsr", j, c), (1, 1), False) for j in range(len(chars))]
    prog = _sdp.LmiProgram(variables)
    eye = np.eye(N)
    prog.add_terms("W>0", np.zeros((N, N)), [("W", -0.5 * eye, eye, 1)])
    for c, v in enumerate(centers):
        _add_center(prog, c, v, C, D, s_w, G_eta, G_phi, n_eps, region, chars, stack, block)
    c = np.zeros(prog.nx)
    c[prog.offsets["mu"][0]] = 1.0
    return prog, c


def _eps_name(stem: str, i: int, c: int) -> str:
    """Multiplier i of centre c: "eps0", "eps1", "epsr0" at the first centre (as a single
    ellipsoid names them), "eps0@3" at centre 3."""
    return f"{stem}{i}" if c == 0 else f"{stem}{i}@{c}"


def _add_center(prog, c, v, C, D, s_w, G_eta, G_phi, n_eps, region, chars, stack, block) -> None:
    """The H∞ block "hinf[c]" and the region blocks "region{j}[c]" of centre c (its own
    (B₀, B₁₀), the shared residual H with its own multipliers). ``block``: (F, φ_s/s_w)
    of a full-block residual [δη, δφ/s_w] = FΔG·diag(I, (φ_s/s_w)I), with G, or None."""
    n = v.n
    N, p = 2 * n, C.shape[0]
    A, B0, B10 = v.A, v.B, v.B1 / s_w
    low = np.vstack([np.zeros((n, n)), np.eye(n)])  # [0; I]: the rows the uncertainty enters
    d = N + n + 2 * n + p
    I = np.eye(d)
    Ex, Ew, Eu, Ee, Ez = (
        I[:, :N],
        I[:, N : N + n],
        I[:, N + n : N + 2 * n],
        I[:, N + 2 * n : N + 3 * n],
        I[:, N + 3 * n :],
    )
    # H is scaled to unit norm and E by the same factor h (HΔE unchanged), so ε is O(1).
    if n_eps == 0:  # D-scaling S ≻ 0 of the repeated block ξ ⊗ I_2n (h: the scale of stack)
        h = max(float(np.sqrt(np.linalg.norm(G_eta + G_phi, 2))), 1e-300)
        groups = [(None, h, h, _eps_name("S", 0, c), np.hstack([Eu, Ee]))]
    elif block is not None:  # E = h·G·diag(I, (φ_s/s_w)I) [u; w], H = [0; F/h]
        h = max(float(np.linalg.norm(block[0], 2)), 1e-300)
        groups = [(block[0] / h, h, h * block[1], _eps_name("eps", 0, c), np.hstack([Eu, Ee]))]
    elif n_eps == 1:
        F = _factor(G_eta + G_phi)
        h = max(float(np.linalg.norm(F, 2)), 1e-300)
        groups = [(F / h, h, h, _eps_name("eps", 0, c), np.hstack([Eu, Ee]))]
    else:
        Fe, Fp = _factor(G_eta), _factor(G_phi)
        he = max(float(np.linalg.norm(Fe, 2)), 1e-300)
        hp = max(float(np.linalg.norm(Fp, 2)), 1e-300)
        groups = [
            (Fe / he, he, None, _eps_name("eps", 0, c), Eu),
            (Fp / hp, None, hp, _eps_name("eps", 1, c), Ee),
        ]
    hu = groups[0][1]
    hw = groups[-1][2]
    eu_rows, ew_rows = Eu, Ee
    if block is not None and n_eps == 1:  # the e rows: h·(G[:, :n]u + (φ_s/s_w)G[:, n:]w)
        Ev = np.hstack([Eu, Ee])
        eu_rows, ew_rows = Ev @ block[2][:, :n], Ev @ block[2][:, n:]
    f0 = Ex @ B10 @ Ew.T + hw * ew_rows @ Ew.T
    f0 = f0 + f0.T - Ew @ Ew.T
    terms = [
        ("W", Ex @ A + Ez @ C, Ex, 1),
        ("Z", -Ex @ B0 - Ez @ D - hu * eu_rows, Ex, 1),
        ("mu", -0.5 * Ez, Ez, p),
    ]
    for F, _, _, var, Ev in groups:
        if F is None:
            Fx = Ex @ low @ stack
            terms += [(var, 0.5 * Fx, Fx, Fx.shape[1] // N), (var, -0.5 * Ev, Ev, 1)]
        else:
            Fx = Ex @ low @ F
            terms += [(var, 0.5 * Fx, Fx, n), (var, -0.5 * Ev, Ev, Ev.shape[1])]
    prog.add_terms(f"hinf[{c}]", f0, terms)
    one = np.eye(1)
    if n_eps == 0:
        eN = np.eye(N)
        prog.add_terms(f"S>0[{c}]", np.zeros((N, N)), [(_eps_name("S", 0, c), -0.5 * eN, eN, 1)])
    for i in range(n_eps):
        name = _eps_name("eps", i, c)
        prog.add_terms(
            f"eps>0[{i}]" if c == 0 else f"eps>0[{i}@{c}]",
            np.zeros((1, 1)),
            [(name, -0.5 * one, one, 1)],
        )
    # δη = FΔ₁, ‖Δ₁‖₂ ≤ 1 (δη = FΔG[:, :n] = FΔ₁‖G[:, :n]‖₂ for a two-sided block)
    Fr0 = _factor(G_eta) if block is None else block[0] * np.linalg.norm(block[2][:, :n], 2)
    hr = max(float(np.linalg.norm(Fr0, 2)), 1e-300)
    Fh = low @ Fr0 / hr
    for j, (Lc, Mc) in enumerate(chars):
        m = Lc.shape[0]
        U, sv, Vt = np.linalg.svd(Mc)
        keep = sv > 1e-12
        U, sv, Vt = U[:, keep], sv[keep], Vt[keep]
        rk = len(sv)
        dr = m * N + rk * n
        Ir = np.eye(dr)
        Ps, Pe = Ir[:, : m * N], Ir[:, m * N :]
        own = _region_block_terms(region, j, A, B0)
        rterms = [(var, Ps @ Lt, Ps @ Rt, q) for var, Lt, Rt, q in own]
        Fr = Ps @ np.kron(U * np.sqrt(sv), Fh)
        er = _eps_name("epsr", j, c)
        rterms += [(er, 0.5 * Fr, Fr, Fr.shape[1]), (er, -0.5 * Pe, Pe, rk * n)]
        cv = np.sqrt(sv)[:, None] * Vt  # (rk, m)
        for col in range(m):
            if np.any(cv[:, col] != 0):
                Lz = -hr * Pe @ np.kron(cv[:, [col]], np.eye(n))
                Rz = Ps @ np.kron(np.eye(m)[:, [col]], np.eye(N))
                rterms.append(("Z", Lz, Rz, 1))
        prog.add_terms(f"region{j}[{c}]", np.zeros((dr, dr)), rterms)
        prog.add_terms(
            f"epsr>0[{j}]" if c == 0 else f"epsr>0[{j}@{c}]",
            np.zeros((1, 1)),
            [(er, -0.5 * one, one, 1)],
        )


def _region_block_terms(region, j: int, A, B0):
    """The terms of region block j at the centre (A, B₀), tightened by REGION_MARGIN."""
    return region_terms(region, A, B0, REGION_MARGIN)[j]


def _accept(prog, sol, N: int):
    """x with μ raised to :func:`certified_mu` (every H∞ block ≺ 0, W̃ ≻ 0) and the other
    blocks within LMI_TOL, or None and why."""
    if sol.status not in ("optimal", "inaccurate") or not np.all(np.isfinite(sol.x)):
        return None, np.inf, f"returned status {sol.raw_status!r}"
    mu, rise = certified_mu(prog, sol.x, N)
    if not np.isfinite(mu) or rise > MU_REPAIR_RTOL:
        return None, np.inf, "its μ does not satisfy the H∞ block"
    x = sol.x.copy()
    x[prog.offsets["mu"][0]] = mu
    margins = _sdp.block_margins(prog, x)
    other = [m for m, lab in zip(margins, prog.labels) if not lab.startswith(("hinf[", "W>0"))]
    if other and max(other) > LMI_TOL:
        return None, np.inf, f"LMI margin {max(other):.2e} > {LMI_TOL:g}"
    return x, float(margins.max()), ""


@single_blas_thread
def synthesize_norm_bounded(
    uset,
    *,
    region: PoleRegion | None = DEFAULT_REGION,
    weights: Weights = DEFAULT_WEIGHTS,
    multipliers: int | str = 2,
    solver: str = "IPM",
    fallback: bool = True,
    time_limit: float = TIME_LIMIT,
    k_bound: float | None = None,
    stop_at_infeasible: bool = False,
) -> NormBoundedResult:
    """Minimise γ over the ellipsoidal set ``uset``; return the verified design.

    Acceptance as in :func:`rbctrl.synthesis.lmi.synthesize`: μ is raised to the smallest
    value the returned (W̃, Z̃, ε) provably satisfy (``eigvalsh`` of the H∞ block), the
    region blocks pass their margin, and then, independently of the LMIs, the H∞ norm
    (:func:`rbctrl.synthesis.norms.hinf_norm`) of every check model of the set (centre
    and principal-axis ends) is ≤ γ(1 + 1e-4) and its poles lie in the region.

    Args:
        uset: :class:`rbctrl.polytope.ellipsoid.EllipsoidSet`.
        region, weights: As :func:`rbctrl.synthesis.lmi.synthesize`.
        multipliers: 1 (one ε for η and φ), 2 (one each) or "full" (a D-scaling
            S ≻ 0, 2n×2n, per centre; see the module docstring).
        solver: First back-end ("IPM", "CLARABEL", "SCS"); the next on failure.
        time_limit: Wall-time cap of the chain [s].
        k_bound: Not supported here (InvalidInputError unless None).
        stop_at_infeasible: End the chain at the first back-end that finds the LMIs
            infeasible (for a caller with a plan B, e.g. ``auto``'s fallback to the PCA
            box: the other back-ends would take seconds to confirm it).

    Raises:
        InfeasibleError: Every back-end that answered found the LMIs infeasible (the
            IPM's Farkas proof holds for a bounded x only, so Clarabel is asked too,
            unless ``stop_at_infeasible``).
        SolverError: No back-end returned an answer that passes the checks.
    """
    if k_bound is not None:
        raise InvalidInputError("a gain bound is not supported over an ellipsoid", value=k_bound)
    if multipliers not in (1, 2, "full"):
        raise InvalidInputError(
            f"multipliers must be 1, 2 or 'full', got {multipliers!r}", value=multipliers
        )
    if solver not in _CHAIN:
        raise InvalidInputError(f"solver must be one of {', '.join(_CHAIN)}", value=solver)
    n = uset.n
    used = 1 if getattr(uset, "block", None) is not None else multipliers
    C, D = weights.matrices(n)
    s_w = max(float(np.abs(v.B1).max()) for v in uset.vertices) or 1.0
    t0 = time.perf_counter()
    prog, c = build_norm_bounded(uset, region, C, D, s_w, multipliers)
    compile_time = time.perf_counter() - t0
    deadline = time.perf_counter() + float(time_limit)
    attempts: list[str] = []
    chain = list(_CHAIN[_CHAIN.index(solver) :]) if fallback else [solver]
    why, infeasible = "", []
    for name in chain:
        left = deadline - time.perf_counter()
        if left <= 0:
            attempts.append(f"{name}:skipped(time cap)")
            break
        opts = {"eps_abs": 1e-9, "eps_rel": 1e-9} if name == "SCS" else None
        try:
            sol = _sdp.solve(prog, c, name, opts, time_limit=left)
        except Exception as exc:  # a back-end crash: the next one
            attempts.append(f"{name}:crashed({type(exc).__name__})")
            why = f"{name} raised {exc!r}"
            continue
        attempts.append(f"{name}:{sol.status}")
        if sol.status == "infeasible":  # the IPM's proof is for |x| <= R: ask the next one
            infeasible.append(f"{name}{'; ' + sol.info if sol.info else ''}")
            if stop_at_infeasible:
                break
            continue
        x, margin, why = _accept(prog, sol, 5 * n)
        if x is None:
            attempts[-1] += ":refused"
            continue
        try:
            fields = _finish(prog, x, uset, region, C, D, s_w, margin)
        except SolverError as exc:
            attempts[-1] += ":refused"
            why = str(exc)
            continue
        k = {1: 1, 2: 2, "full": 0}[used]
        n_c = len(getattr(uset, "centers", (None,)))
        eps = tuple(
            float(x[prog.offsets[_eps_name("eps", i, c)][0]]) for c in range(n_c) for i in range(k)
        )
        return NormBoundedResult(
            **fields,
            vertices=uset.vertices,
            solver=sol.solver,
            status=sol.status,
            compile_time=compile_time,
            solve_time=sol.solve_time,
            region=region,
            weights=weights,
            mode="robust",
            iterations=sol.iterations,
            attempts=tuple(attempts),
            multipliers=used,
            epsilon=eps,
            n_directions=uset.rank,
        )
    if infeasible:
        raise InfeasibleError(
            f"norm-bounded LMIs infeasible for region={region}, weights={weights} "
            f"({', '.join(infeasible)})",
            region=region,
            weights=weights,
            k_bound=None,
            attempts=tuple(attempts),
        )
    raise SolverError(f"no verified norm-bounded solution: {why}", attempts=tuple(attempts))


def _finish(prog, x, uset, region, C, D, s_w, margin) -> dict:
    """K = Z̃W̃⁻¹, γ = s_w√μ, W = W̃/μ and the independent norms and poles of the check models."""
    mu = float(x[prog.offsets["mu"][0]])
    Wt, Zt = prog.value("W", x), prog.value("Z", x)
    try:
        K = np.linalg.solve(Wt.T, Zt.T).T
        gamma = float(np.sqrt(mu) * s_w)
        poles = np.array([np.linalg.eigvals(v.A - v.B @ K) for v in uset.vertices])
        norms = np.array([hinf_norm(*closed_loop(v, K, C, D)) for v in uset.vertices])
    except (np.linalg.LinAlgError, ValueError, FloatingPointError) as exc:
        raise SolverError(f"the solution cannot be finished ({exc})", value=mu) from exc
    if not np.all(norms <= gamma * (1 + HINF_RTOL)):
        raise SolverError(
            f"independent H∞ norm {norms.max():.6g} exceeds γ = {gamma:.6g}",
            value=float(norms.max()),
        )
    violation = -np.inf if region is None else region_violation(poles, region)
    if violation > 1e-6:
        raise SolverError(f"closed-loop poles leave {region} by {violation:.2e}", value=poles)
    return {
        "K": K,
        "gamma": gamma,
        "W": Wt / mu,
        "poles": poles,
        "hinf_norms": norms,
        "lmi_margin": margin,
        "region_violation": max(violation, 0.0),
    }
