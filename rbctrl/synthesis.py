"""Robust H∞ state feedback by LMIs, Eqs. (35)-(36) of the paper, with pole regions.

For every vertex (A, B_i, B1_i) of the polytope of Eq. (21) and the performance output
:math:`z = Cx + Du` (no feed-through from w), Eq. (35) with a common :math:`W \\succ 0`
(quadratic stability) and :math:`Z = KW` reads, by a Schur complement on its −μI block
and the change of variables :math:`\\tilde W = μW`, :math:`\\tilde Z = μZ`,

.. math::
    \\begin{bmatrix} A\\tilde W + \\tilde W A^T - B_i\\tilde Z - \\tilde Z^T B_i^T + B_{1i}B_{1i}^T
    & (C\\tilde W - D\\tilde Z)^T \\\\ C\\tilde W - D\\tilde Z & -μI \\end{bmatrix} \\preceq 0,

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

Solver and speed (measured on this project's shared 2-core machine, load average 1.5–5;
n = 7 joints and 16 vertices is :func:`benchmark_lmi` (7, 16): 204 variables, blocks of
size 35 (H∞), 14 and 28 (region) per vertex):

* Clarabel on this program: 19.5–24.6 s (n = 7), 6.1–9.1 s (n = 6), 0.25–0.5 s (the
  64-vertex RR box). Its KKT system carries a dense svec(d)×svec(d) block per PSD cone.
* The default "IPM" (:mod:`rbctrl._ipm`, NT direction, Mehrotra predictor–corrector,
  normal equations from the blocks' Kronecker structure): 19–25 iterations to 1e-8;
  n = 7: 1.1 s on a quiet machine, 1.8–2.0 s under load; n = 6: 0.9 s; RR box: 0.14–0.2 s.
  γ agrees with Clarabel's to ≤ 1e-6 relative (lower or equal, every block re-checked).
  Generic low-rank or dense Schur complements of the same IPM took 4–8 s for n = 7
  (M assembled from d×R factors, R ≈ 600 per block), so the structure is what matters.
  SciPy's Cholesky of the 204×204 normal matrix stalled for up to 0.5 s per call on the
  busy machine (threaded LAPACK); NumPy's does not, and the IPM uses it.
* ``region_vertices="nominal"`` (region at the mean B, every vertex's poles checked
  afterwards): n = 7 in 0.6 s with the IPM; for UR5's PCA box the vertex poles leave the
  region by more than :data:`REGION_RTOL`, so it re-solves with "all", hence not the
  default.
* Clarabel settings (n = 6, 16 vertices, 8.5 s, 26 iterations): tol_gap_abs/rel and
  tol_feas 1e-7 → 8.8 s, 24 iterations (no gain); presolve and chordal decomposition off
  → 12.0 s; region at the nominal B only → 34 s (slower, not faster). Kept at defaults.
* The zero-row reduction of C, D does not apply: z = [q x; ρu] has no zero rows for
  q > 0, ρ > 0.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from rbctrl import _sdp
from rbctrl._program import build_program
from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.polytope import Vertex, error_model
from rbctrl.regions import PoleRegion, region_violation
from rbctrl.verification import closed_loop, hinf_norm

__all__ = [
    "GainBlowupWarning",
    "SynthesisResult",
    "Weights",
    "benchmark_lmi",
    "benchmark_rows",
    "synthesize",
    "synthetic_vertices",
]

BLOWUP_GAIN = 1e4
REGION_MARGIN = 1e-6
#: With ``region_vertices="nominal"``, vertex poles may leave the region by this much
#: (relative, :func:`rbctrl.regions.region_violation`) before the region is imposed at
#: every vertex instead.
REGION_RTOL = 1e-3
LMI_TOL = 1e-7
FALLBACK = {"IPM": "CLARABEL", "CLARABEL": "SCS", "SCS": None}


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
        iterations, attempts: Solver iterations; every "solver:status" tried, in order.
        region_vertices: Where the region LMIs were imposed ("all" or "nominal").
        region_violation: Largest relative distance of a vertex pole outside the region
            (0 when all are inside; see :func:`synthesize`).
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
    region_vertices: str = "all"
    region_violation: float = 0.0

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
            "region_vertices": self.region_vertices,
            "region_violation": self.region_violation,
        }


DEFAULT_REGION = PoleRegion()
DEFAULT_WEIGHTS = Weights()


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
    solver: str = "auto",
    solver_options: dict | None = None,
    k_bound: float | None = None,
    fallback: bool = True,
    region_vertices: str = "all",
) -> SynthesisResult:
    """Minimise γ over the polytope, Eq. (35) with regions; return the verified design.

    Whatever the solver, the answer is re-checked: every LMI block's largest eigenvalue
    (``lmi_margin``), the independent H∞ norm of every vertex (≤ γ(1 + 1e-4)) and every
    vertex's closed-loop poles against the region; a solution failing a check counts as a
    failed attempt and the next solver is tried.

    Args:
        vertices: Vertices (A, B_i, B1_i) of Eq. (21).
        region: LMI pole region (``None``: stability only).
        weights: Performance output weights (see :class:`Weights`).
        mode: "robust" (the defaults above) or "paper": Eq. (35) literally (C = I, D = 0,
            D1 = 0, no region); warns with :class:`GainBlowupWarning` if max|K| > 1e4.
        solver: "auto" (default: "IPM" in robust mode, "CLARABEL" in paper mode, whose
            program has no finite optimum), "IPM" (:mod:`rbctrl._ipm`), "CLARABEL" or "SCS".
        solver_options: Passed to the first solver only (e.g. ``{"max_iter": 3}``).
        k_bound: Optional bound κ on the spectral norm ‖K‖₂ (conservative: via W̃ ⪰ tI and
            ‖Z̃‖₂ ≤ κt).
        fallback: Retry with the next solver (IPM → Clarabel → SCS with eps 1e-9) on failure.
        region_vertices: "all" imposes the region LMIs at every distinct B of the vertices
            (with the common W̃ this certifies the region on the whole polytope: the LMIs
            are affine in B). "nominal" imposes them at the mean B only (for arms
            η ≈ I ± 1e-3, so the vertices' poles differ little) and checks every vertex's
            poles afterwards: a pole outside by at most :data:`REGION_RTOL` (relative) is
            accepted and reported in ``region_violation``; beyond that the program is
            re-solved with "all". The H∞ certificate is at every vertex in both cases.

    Raises:
        InfeasibleError: The LMIs have no solution for this region, weights and bound.
        SolverError: No solver returned a solution that passes the re-checks.
    """
    vs = _check_vertices(vertices)
    if mode == "paper":
        region, weights, k_bound = None, Weights(rho=0.0), None
    elif mode != "robust":
        raise InvalidInputError(f"mode must be 'robust' or 'paper', got {mode!r}", value=mode)
    if region_vertices not in ("all", "nominal"):
        raise InvalidInputError(
            f"region_vertices must be 'all' or 'nominal', got {region_vertices!r}",
            value=region_vertices,
        )
    if solver == "auto":
        solver = "CLARABEL" if mode == "paper" else "IPM"
    n = vs[0].n
    C, D = weights.matrices(n)
    s_w = max(float(np.abs(v.B1).max()) for v in vs) or 1.0
    attempts: list[str] = []
    try:
        return _solve(
            vs,
            region,
            weights,
            mode,
            solver,
            solver_options,
            k_bound,
            fallback,
            region_vertices,
            C,
            D,
            s_w,
            attempts,
        )
    except _RegionMissed:
        attempts.append("region_vertices:nominal->all")
        return _solve(
            vs,
            region,
            weights,
            mode,
            solver,
            solver_options,
            k_bound,
            fallback,
            "all",
            C,
            D,
            s_w,
            attempts,
        )


class _RegionMissed(Exception):
    """A "nominal" design has a vertex pole outside the region by more than REGION_RTOL."""


def _solve(
    vs,
    region,
    weights,
    mode,
    solver,
    options,
    k_bound,
    fallback,
    region_vertices,
    C,
    D,
    s_w,
    attempts,
):
    t0 = time.perf_counter()
    prog, c = build_program(vs, region, C, D, k_bound, s_w, region_vertices, REGION_MARGIN)
    compile_time = time.perf_counter() - t0
    asked = f"region={region}, weights={weights}, k_bound={k_bound}"
    name, opts, last_err = solver, options, None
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
            finite = bool(np.all(np.isfinite(sol.x)))
            margin = float(_sdp.block_margins(prog, sol.x).max()) if finite else np.inf
            ok = sol.status == "optimal" or (sol.status == "inaccurate" and margin <= LMI_TOL)
            if mode == "paper":
                ok = ok or finite
            if ok:
                try:
                    rtol = 1e-6 if region_vertices == "all" else np.inf
                    res = _finish(prog, sol, vs, region, mode, C, D, s_w, margin, rtol)
                except SolverError as exc:
                    last_err = f"{name}: {exc}"
                    attempts[-1] += ":refused"
                else:
                    if res["region_violation"] > REGION_RTOL and region_vertices == "nominal":
                        raise _RegionMissed
                    return SynthesisResult(
                        **res,
                        vertices=vs,
                        solver=sol.solver,
                        status=sol.status,
                        compile_time=compile_time,
                        solve_time=sol.solve_time,
                        region=region,
                        weights=weights,
                        mode=mode,
                        iterations=sol.iterations,
                        attempts=tuple(attempts),
                        region_vertices=region_vertices,
                    )
            else:
                last_err = f"{name} returned status {sol.raw_status!r}, LMI margin {margin:.2e}"
        name = FALLBACK.get(name) if fallback else None
        opts = {"eps_abs": 1e-9, "eps_rel": 1e-9} if name == "SCS" else None
    raise SolverError(f"no verified solution for {asked}: {last_err}", attempts=tuple(attempts))


def _finish(prog, sol, vs, region, mode, C, D, s_w, margin, region_rtol) -> dict:
    """K, γ and the independent checks (raises SolverError if one fails)."""
    mu_s = float(sol.x[prog.offsets["mu"][0]])
    Wt = prog.value("W", sol.x)
    Zt = prog.value("Z", sol.x)
    K = np.linalg.solve(Wt.T, Zt.T).T  # Eq. (36): K = Z W⁻¹
    gamma = float(np.sqrt(max(mu_s, 0.0)) * s_w)
    poles = np.array([np.linalg.eigvals(v.A - v.B @ K) for v in vs])
    norms = np.array([hinf_norm(*closed_loop(v, K, C, D)) for v in vs])
    violation = -np.inf if region is None else region_violation(poles, region)
    if mode == "paper":
        if np.abs(K).max() > BLOWUP_GAIN:
            warnings.warn(
                f"Eq. (35) as written has no finite optimum: max|K| = {np.abs(K).max():.3g} > "
                f"{BLOWUP_GAIN:g} (γ = {gamma:.3g}); use mode='robust'",
                GainBlowupWarning,
                stacklevel=4,
            )
    else:
        if not np.all(norms <= gamma * (1 + 1e-4)):
            raise SolverError(
                f"independent H∞ norm {norms.max():.6g} exceeds the LMI bound γ = {gamma:.6g}",
                value=float(norms.max()),
            )
        if region is not None and violation > region_rtol:
            raise SolverError(f"closed-loop poles leave {region} by {violation:.2e}", value=poles)
    return {
        "K": K,
        "gamma": gamma,
        "W": Wt / mu_s if mu_s > 0 else Wt,
        "poles": poles,
        "hinf_norms": norms,
        "lmi_margin": margin,
        "region_violation": max(violation, 0.0),
    }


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


def benchmark_rows(quick: bool = False) -> list[dict]:
    """Rows for ``benchmarks/run.py``; see :func:`rbctrl.synthesis_benchmarks.benchmark_rows`."""
    from rbctrl.synthesis_benchmarks import benchmark_rows as rows

    return rows(quick=quick)
