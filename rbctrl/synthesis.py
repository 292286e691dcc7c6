"""Robust H∞ state feedback by LMIs, Eqs. (35)-(36) of the paper, with pole regions.

For every vertex (A, B_i, B1_i) of the polytope of Eq. (21) and the performance output
:math:`z = Cx + Du` (no feed-through from w), Eq. (35) with a common :math:`W \\succ 0`
(quadratic stability) and :math:`Z = KW` reads, by a Schur complement on its −μI block
and the change of variables :math:`\\tilde W = μW`, :math:`\\tilde Z = μZ`,

.. math::
    \\begin{bmatrix} A\\tilde W + \\tilde W A^T - B_i\\tilde Z - \\tilde Z^T B_i^T + B_{1i}B_{1i}^T
    & (C\\tilde W + D\\tilde Z)^T \\\\ C\\tilde W + D\\tilde Z & -μI \\end{bmatrix} \\preceq 0,

which is Eq. (35) exactly, one block row smaller. We minimise μ = γ²; K = Z̃W̃⁻¹
(Eq. (36), sign convention u = −Kx, so A_cl = A − BK). The LMI is affine in B and convex
in B1, so the vertex conditions certify the whole polytope. Pole regions (Chilali &
Gahinet 1996) share the same W̃ (:mod:`rbctrl.regions`). The disturbance is scaled by
s_w = max|B1| before solving (γ scales with it) to keep the data O(1).

Why not the paper's literal weights: with C = I, D = 0 and no region, γ → 0 only as
‖K‖ → ∞, so Eq. (35) has no finite optimum (``mode="paper"`` reproduces this and emits
:class:`GainBlowupWarning`). The defaults add a control penalty z = [x; ρu] with ρ = 0.01
(u is a commanded acceleration [rad/s²]: 100 rad/s² costs as much as 1 rad of error) and
the region Re s < −1, |s| < 100 [rad/s] (settling within ~4 s; poles well below typical
0.5–1 kHz torque-loop rates), which together give finite gains of the paper's order.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from rbctrl import _sdp
from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.polytope import Vertex, error_model
from rbctrl.regions import PoleRegion, in_region, region_blocks
from rbctrl.verification import closed_loop, hinf_norm

__all__ = [
    "GainBlowupWarning",
    "SynthesisResult",
    "Weights",
    "benchmark_lmi",
    "synthesize",
    "synthetic_vertices",
]

BLOWUP_GAIN = 1e4
REGION_MARGIN = 1e-6
LMI_TOL = 1e-7
FALLBACK = {"CLARABEL": "SCS", "IPM": "CLARABEL", "SCS": None}


class GainBlowupWarning(RuntimeWarning):
    """The synthesised gain has entries above 1e4: Eq. (35) had no finite optimum."""


@dataclass(frozen=True)
class Weights:
    """Performance output :math:`z = [\\mathrm{diag}(q)\\,x;\\ ρu]` (so D1 = 0).

    Attributes:
        rho: Control penalty ρ ≥ 0 [rad/(rad/s²)]; 0 gives the paper's C = I, D = 0.
        state_weight: q, a scalar or 2n entries (position then velocity weights).
    """

    rho: float = 0.01
    state_weight: float | tuple[float, ...] = 1.0

    def __post_init__(self) -> None:
        if not np.isfinite(self.rho) or self.rho < 0:
            raise InvalidInputError(f"rho must be finite and >= 0, got {self.rho}", value=self.rho)
        q = np.atleast_1d(np.asarray(self.state_weight, dtype=float))
        if not np.all(np.isfinite(q)) or np.any(q < 0):
            raise InvalidInputError(f"state_weight must be >= 0, got {self.state_weight}", value=q)

    def matrices(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """(C, D) with shapes (3n, 2n) and (3n, n) — or (2n, ·) when ρ = 0."""
        q = np.broadcast_to(np.asarray(self.state_weight, dtype=float), (2 * n,))
        C = np.diag(q)
        D = np.zeros((2 * n, n))
        if self.rho > 0:
            C = np.vstack([C, np.zeros((n, 2 * n))])
            D = np.vstack([D, self.rho * np.eye(n)])
        return C, D

    def to_dict(self) -> dict:
        """JSON-able form."""
        q = self.state_weight
        return {"rho": self.rho, "state_weight": q if np.isscalar(q) else list(q)}


@dataclass(frozen=True)
class SynthesisResult:
    """A certified design: u = −Kx with ‖T_zw‖∞ ≤ γ on every vertex.

    Attributes:
        K: Gain, shape (n, 2n).
        gamma: LMI bound γ = √μ.
        W: Common Lyapunov matrix W = P⁻¹ of Eq. (35), shape (2n, 2n).
        vertices: The vertices used.
        solver, status: Back-end that produced the accepted solution and its status.
        compile_time, solve_time: Assembly and solver wall time [s].
        poles: Closed-loop poles per vertex, shape (n_vertices, 2n).
        hinf_norms: Independent H∞ norm per vertex (Hamiltonian test).
        region, weights, mode: What was asked.
        lmi_margin: Largest normalised eigenvalue over all LMI blocks (≤ 0 is feasible).
    """

    K: np.ndarray
    gamma: float
    W: np.ndarray
    vertices: tuple[Vertex, ...]
    solver: str
    status: str
    compile_time: float
    solve_time: float
    poles: np.ndarray
    hinf_norms: np.ndarray
    region: PoleRegion | None
    weights: Weights
    mode: str
    lmi_margin: float
    iterations: int = 0
    attempts: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict:
        """JSON-able form (complex poles as [re, im] pairs)."""
        return {
            "K": self.K.tolist(),
            "gamma": self.gamma,
            "W": self.W.tolist(),
            "n_vertices": len(self.vertices),
            "solver": self.solver,
            "status": self.status,
            "compile_time": self.compile_time,
            "solve_time": self.solve_time,
            "poles": [[[p.real, p.imag] for p in row] for row in self.poles],
            "hinf_norms": [float(v) if np.isfinite(v) else "inf" for v in self.hinf_norms],
            "region": None if self.region is None else self.region.to_dict(),
            "weights": self.weights.to_dict(),
            "mode": self.mode,
            "lmi_margin": self.lmi_margin,
            "iterations": self.iterations,
            "attempts": list(self.attempts),
        }


DEFAULT_REGION = PoleRegion()
DEFAULT_WEIGHTS = Weights()


def _build(vertices, region, C, D, k_bound, s_w):
    n = vertices[0].n
    N = 2 * n
    p = C.shape[0]
    variables = [("W", (N, N), True), ("Z", (n, N), False), ("mu", (1, 1), False)]
    if k_bound is not None:
        variables.append(("t", (1, 1), False))
    prog = _sdp.LmiProgram(variables)
    A = vertices[0].A
    prog.add("W>0", lambda b: -b["W"])
    seen_B: list[np.ndarray] = []
    for i, v in enumerate(vertices):
        B, B1 = v.B, v.B1 / s_w

        def hinf(b, B=B, B1=B1):  # Eq. (35) after the Schur step above
            W, Z, mu = b["W"], b["Z"], b["mu"]
            Q = A @ W - B @ Z
            Q = Q + np.swapaxes(Q, 1, 2) + B1 @ B1.T
            G = C @ W + D @ Z
            top = np.concatenate([Q, np.swapaxes(G, 1, 2)], axis=2)
            bot = np.concatenate([G, -mu * np.eye(p)], axis=2)
            return np.concatenate([top, bot], axis=1)

        prog.add(f"hinf[{i}]", hinf)
        if region is not None and not any(np.array_equal(B, s) for s in seen_B):
            seen_B.append(B)
            for j in range(len(region.characteristic())):

                def reg(b, B=B, j=j):  # Chilali & Gahinet (1996), Thm 2.2
                    return region_blocks(region, A @ b["W"] - B @ b["Z"], b["W"], REGION_MARGIN)[j]

                prog.add(f"region{j}[{i}]", reg)
    if k_bound is not None:
        kb = float(k_bound)
        prog.add("W>tI", lambda b: b["t"] * np.eye(N) - b["W"])

        def normz(b):  # ‖Z̃‖ ≤ κ t and W̃ ⪰ tI give ‖K‖₂ ≤ κ
            Z, t = b["Z"], b["t"]
            top = np.concatenate([kb * t * np.eye(n), Z], axis=2)
            bot = np.concatenate([np.swapaxes(Z, 1, 2), kb * t * np.eye(N)], axis=2)
            return -np.concatenate([top, bot], axis=1)

        prog.add("|K|<k", normz)
    c = np.zeros(prog.nx)
    c[prog.offsets["mu"][0]] = 1.0
    return prog, c


def _check_vertices(vertices) -> tuple[Vertex, ...]:
    vs = tuple(vertices)
    if not vs:
        raise InvalidInputError("at least one vertex is required", value=0)
    n = vs[0].n
    for i, v in enumerate(vs):
        shapes = (np.shape(v.A), np.shape(v.B), np.shape(v.B1))
        if shapes != ((2 * n, 2 * n), (2 * n, n), (2 * n, n)):
            raise InvalidInputError(
                f"vertex {i}: inconsistent shapes {shapes} for n={n}", value=shapes
            )
        if not all(np.all(np.isfinite(m)) for m in (v.A, v.B, v.B1)):
            raise InvalidInputError(f"vertex {i}: non-finite entries", value=i)
    return vs


def synthesize(
    vertices: Sequence[Vertex],
    *,
    region: PoleRegion | None = DEFAULT_REGION,
    weights: Weights = DEFAULT_WEIGHTS,
    mode: str = "robust",
    solver: str = "CLARABEL",
    solver_options: dict | None = None,
    k_bound: float | None = None,
    fallback: bool = True,
) -> SynthesisResult:
    """Minimise γ over the polytope, Eq. (35) with regions; return the verified design.

    Args:
        vertices: Vertices (A, B_i, B1_i) of Eq. (21).
        region: LMI pole region imposed at every vertex (``None``: stability only).
        weights: Performance output weights (see :class:`Weights`).
        mode: "robust" (the defaults above) or "paper": Eq. (35) literally (C = I, D = 0,
            D1 = 0, no region); warns with :class:`GainBlowupWarning` if max|K| > 1e4.
        solver: "CLARABEL" (default), "SCS" or "IPM" (rbctrl's experimental interior point).
        solver_options: Passed to the first solver only (e.g. ``{"max_iter": 3}``).
        k_bound: Optional bound κ on the spectral norm ‖K‖₂ (conservative: via W̃ ⪰ tI and
            ‖Z̃‖₂ ≤ κt).
        fallback: Retry with the next solver (Clarabel → SCS with eps 1e-9) on failure.

    Raises:
        InfeasibleError: The LMIs have no solution for this region, weights and bound.
        SolverError: No solver returned a solution that passes the re-checks.
    """
    vs = _check_vertices(vertices)
    if mode == "paper":
        region, weights, k_bound = None, Weights(rho=0.0), None
    elif mode != "robust":
        raise InvalidInputError(f"mode must be 'robust' or 'paper', got {mode!r}", value=mode)
    n = vs[0].n
    C, D = weights.matrices(n)
    s_w = max(float(np.abs(v.B1).max()) for v in vs) or 1.0
    t0 = time.perf_counter()
    prog, c = _build(vs, region, C, D, k_bound, s_w)
    compile_time = time.perf_counter() - t0
    asked = f"region={region}, weights={weights}, k_bound={k_bound}"
    attempts: list[str] = []
    name, opts, last_err = solver, solver_options, None
    while name is not None:
        try:
            sol = _sdp.solve(prog, c, name, opts)
        except ValueError as exc:
            raise InvalidInputError(str(exc), value=name) from exc
        except Exception as exc:  # a back-end crash
            sol, last_err = None, f"{name} raised {exc!r}"
        if sol is not None:
            attempts.append(f"{name}:{sol.status}")
            if sol.status == "infeasible":
                raise InfeasibleError(
                    f"LMIs infeasible for {asked} ({name})",
                    region=region,
                    weights=weights,
                    k_bound=k_bound,
                )
            margin = (
                float(_sdp.block_margins(prog, sol.x).max())
                if np.all(np.isfinite(sol.x))
                else np.inf
            )
            ok = sol.status == "optimal" or margin <= LMI_TOL
            if mode == "paper":
                ok = ok or np.all(np.isfinite(sol.x))
            if ok:
                return _finish(
                    prog,
                    sol,
                    vs,
                    region,
                    weights,
                    mode,
                    C,
                    D,
                    s_w,
                    compile_time,
                    margin,
                    tuple(attempts),
                )
            last_err = f"{name} returned status {sol.raw_status!r}, LMI margin {margin:.2e}"
        name = FALLBACK.get(name) if fallback else None
        opts = {"eps_abs": 1e-9, "eps_rel": 1e-9} if name == "SCS" else None
    raise SolverError(f"no verified solution for {asked}: {last_err}", attempts=tuple(attempts))


def _finish(prog, sol, vs, region, weights, mode, C, D, s_w, compile_time, margin, attempts):
    mu_s = float(sol.x[prog.offsets["mu"][0]])
    Wt = prog.value("W", sol.x)
    Zt = prog.value("Z", sol.x)
    K = np.linalg.solve(Wt.T, Zt.T).T  # Eq. (36): K = Z W⁻¹
    gamma = float(np.sqrt(max(mu_s, 0.0)) * s_w)
    poles = np.array([np.linalg.eigvals(v.A - v.B @ K) for v in vs])
    norms = np.array([hinf_norm(*closed_loop(v, K, C, D)) for v in vs])
    if mode == "paper":
        if np.abs(K).max() > BLOWUP_GAIN:
            warnings.warn(
                f"Eq. (35) as written has no finite optimum: max|K| = {np.abs(K).max():.3g} > "
                f"{BLOWUP_GAIN:g} (γ = {gamma:.3g}); use mode='robust'",
                GainBlowupWarning,
                stacklevel=3,
            )
    else:
        if not np.all(norms <= gamma * (1 + 1e-4)):
            raise SolverError(
                f"independent H∞ norm {norms.max():.6g} exceeds the LMI bound γ = {gamma:.6g}",
                value=float(norms.max()),
            )
        if region is not None and not all(in_region(p, region) for p in poles):
            raise SolverError(f"closed-loop poles leave {region}", value=poles)
    return SynthesisResult(
        K=K,
        gamma=gamma,
        W=Wt / mu_s if mu_s > 0 else Wt,
        vertices=vs,
        solver=sol.solver,
        status=sol.status,
        compile_time=compile_time,
        solve_time=sol.solve_time,
        poles=poles,
        hinf_norms=norms,
        region=region,
        weights=weights,
        mode=mode,
        lmi_margin=margin,
        iterations=sol.iterations,
        attempts=attempts,
    )


def synthetic_vertices(n: int, n_vertices: int, seed: int | np.random.Generator) -> list[Vertex]:
    """Arm-like vertices: η = I + U(±1e-3), φ = M⁻¹ with M SPD, eigenvalues in 0.01..5 kg·m²."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n_vertices):
        Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
        M = Q @ np.diag(np.exp(rng.uniform(np.log(0.01), np.log(5.0), n))) @ Q.T
        eta = np.eye(n) + rng.uniform(-1e-3, 1e-3, (n, n))
        out.append(error_model(eta, np.linalg.inv(0.5 * (M + M.T))))
    return out


def benchmark_lmi(n: int, n_vertices: int, seed: int = 0, **kwargs) -> dict:
    """Time one default design on :func:`synthetic_vertices` (compile and solve separate)."""
    res = synthesize(synthetic_vertices(n, n_vertices, seed), **kwargs)
    return {
        "n": n,
        "n_vertices": n_vertices,
        "compile_s": res.compile_time,
        "solve_s": res.solve_time,
        "status": res.status,
        "solver": res.solver,
        "gamma": res.gamma,
        "max_abs_K": float(np.abs(res.K).max()),
    }
