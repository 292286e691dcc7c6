"""Eq. (35) with pole regions as an open cvxpy model: add constraints, pick any solver.

The program is the one :func:`rbctrl.synthesis.lmi.synthesize` solves with its structured IPM,
written block by block as in the paper. For every vertex i (A, B_i, B1_i) and the
performance output z = Cx + Du (D1 = 0), with Z = KW and u = −Kx,

.. math::
    \\min μ \\quad \\text{s.t.} \\quad W \\succeq 0, \\quad
    \\begin{bmatrix} Q_i & B_{1i} & (CW - DZ)^T \\\\ * & -μI & 0 \\\\ * & * & -I
    \\end{bmatrix} \\preceq 0, \\quad Q_i = AW + WA^T - B_iZ - Z^TB_i^T,

which is Eq. (35) with the paper's +B Z written for u = −Kx, and for each pole region
(L, M) of Chilali & Gahinet (1996, Thm 2.2) and each distinct B_i,
:math:`L ⊗ W + M ⊗ (AW - B_iZ) + M^T ⊗ (AW - B_iZ)^T \\preceq 0`. With a gain bound κ:
W ⪰ tI and [[−κtI, −Z], [−Zᵀ, −κtI]] ⪯ 0 (so ‖K‖₂ ≤ ‖Z‖₂‖W⁻¹‖₂ ≤ κ).

Here μ = γ², W = P⁻¹ and Z = KW exactly as in the paper. The IPM solves the same program
after a Schur complement on the −I block and the change of variables W̃ = μ_sW, Z̃ = μ_sZ,
μ_s = μ/s_w², with B1 scaled by s_w = max|B1| (:mod:`rbctrl.synthesis.lmi`), so both have the
same optimal γ; a cvxpy solution is mapped onto the IPM's variables by that change and
accepted and verified by the same checks (:func:`rbctrl.synthesis.result.certify_solution`).
The cvxpy model is posed unscaled: with B1/s_w, μ is ~1e-4 for the arms here while W stays
~1e2, and Clarabel then stops at a γ 36 % too high with status "optimal" (measured on
``synthetic_vertices(2, 2, 0)`` without region); unscaled, it meets the IPM's γ to 1e-6.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import cvxpy as cp
import numpy as np

from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.synthesis import _sdp
from rbctrl.synthesis._acceptance import accept_answer
from rbctrl.synthesis._program import build_program, region_Bs
from rbctrl.synthesis.problem import DEFAULT_REGION, LMI_TOL, MU_REPAIR_RTOL, REGION_MARGIN
from rbctrl.synthesis.problem import check_vertices as _check_vertices
from rbctrl.synthesis.regions import PoleRegion
from rbctrl.synthesis.result import SynthesisResult, certify_solution
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS, Weights

__all__ = ["DEFAULT_CVXPY_SOLVER", "LmiModel", "build_lmi_model", "model_result"]

#: cvxpy solver used when none is named.
DEFAULT_CVXPY_SOLVER = "CLARABEL"

_STATUS = {
    cp.OPTIMAL: "optimal",
    cp.OPTIMAL_INACCURATE: "inaccurate",
    cp.INFEASIBLE: "infeasible",
    cp.INFEASIBLE_INACCURATE: "infeasible",
    cp.UNBOUNDED: "unbounded",
    cp.UNBOUNDED_INACCURATE: "unbounded",
}


def _sym(F):
    """(F + Fᵀ)/2: the blocks are symmetric by construction; cvxpy is told so."""
    return 0.5 * (F + F.T)


@dataclass(frozen=True)
class LmiModel:
    """The cvxpy program of Eq. (35) with regions, its variables and what it was built from.

    Attributes:
        problem: ``cvxpy.Problem`` minimising ``mu``.
        W: Lyapunov matrix W = P⁻¹, symmetric (2n, 2n).
        Z: Z = KW, shape (n, 2n).
        mu: μ = γ², scalar.
        t: Lower bound of W (only with ``k_bound``), else ``None``.
        s_w: The default path's disturbance scaling max|B1| (the model is unscaled).
        vertices, region, weights, mode, k_bound, region_vertices: What was asked.
        constraints: Names of the base constraints, in the order of ``problem.constraints``.
    """

    problem: cp.Problem
    W: cp.Variable
    Z: cp.Variable
    mu: cp.Variable
    t: cp.Variable | None
    s_w: float
    vertices: tuple
    region: PoleRegion | None
    weights: Weights
    mode: str
    k_bound: float | None
    region_vertices: str
    constraints: tuple[str, ...] = field(default=())

    @property
    def K(self) -> np.ndarray:
        """K = Z W⁻¹ (Eq. (36)) at the current variable values."""
        return np.linalg.solve(self.W.value.T, self.Z.value.T).T

    @property
    def gamma(self) -> float:
        """γ = √μ at the current value of ``mu``."""
        return float(np.sqrt(max(float(self.mu.value), 0.0)))

    def with_constraints(self, *constraints) -> LmiModel:
        """A copy whose problem has ``constraints`` (cvxpy constraints on W, Z, mu) added."""
        problem = cp.Problem(self.problem.objective, [*self.problem.constraints, *constraints])
        return replace(self, problem=problem)


def _model(vertices, region, C, D, k_bound, region_vertices, margin) -> dict:
    """Variables and named constraints of the program (see the module docstring)."""
    n = vertices[0].n
    N, p = 2 * n, C.shape[0]
    W = cp.Variable((N, N), symmetric=True, name="W")
    Z = cp.Variable((n, N), name="Z")
    mu = cp.Variable(name="mu")
    cons: list[tuple[str, object]] = [("W>0", W >> 0)]
    zero = np.zeros((n, p))
    for i, v in enumerate(vertices):
        Q = v.A @ W + W @ v.A.T - v.B @ Z - Z.T @ v.B.T  # each vertex's own A_i
        G = (C @ W - D @ Z).T  # W Cᵀ − Zᵀ Dᵀ: z = (C − DK) x
        F = cp.bmat([[Q,      v.B1,             G],
                     [v.B1.T, -mu * np.eye(n),  zero],
                     [G.T,    zero.T,           -np.eye(p)]])  # fmt: skip
        cons.append((f"hinf[{i}]", _sym(F) << 0))  # Eq. (35)
    if region is not None:
        for i, (A, B) in enumerate(region_Bs(vertices, region_vertices)):
            AW = A @ W - B @ Z  # A_cl W
            for j, (L, M) in enumerate(region.characteristic(margin)):
                m = L.shape[0]
                F = cp.bmat([[L[a, b] * W + M[a, b] * AW + M[b, a] * AW.T for b in range(m)]
                             for a in range(m)])  # fmt: skip
                cons.append((f"region{j}[{i}]", _sym(F) << 0))  # Chilali & Gahinet, Thm 2.2
    t = None
    if k_bound is not None:
        t = cp.Variable(name="t")
        kb = float(k_bound)
        cons.append(("W>tI", W >> t * np.eye(N)))
        F = cp.bmat([[-kb * t * np.eye(n), -Z], [-Z.T, -kb * t * np.eye(N)]])
        cons.append(("|K|<k", _sym(F) << 0))
    problem = cp.Problem(cp.Minimize(mu), [c for _, c in cons])
    return {"problem": problem, "W": W, "Z": Z, "mu": mu, "t": t,
            "constraints": tuple(name for name, _ in cons)}  # fmt: skip


def build_lmi_model(
    vertices,
    *,
    region: PoleRegion | None = DEFAULT_REGION,
    weights: Weights = DEFAULT_WEIGHTS,
    mode: str = "robust",
    k_bound: float | None = None,
    region_vertices: str = "all",
) -> LmiModel:
    """Eq. (35) with regions over ``vertices``, as :func:`rbctrl.synthesis.lmi.synthesize` poses it.

    Args:
        vertices: Vertices (A, B_i, B1_i) of Eq. (21).
        region: Pole region (``None``: stability only).
        weights, mode, k_bound, region_vertices: As for :func:`~rbctrl.synthesis.lmi.synthesize`
            ("paper" drops the region, ρ and the bound; "nominal" imposes the region at the
            mean B only).

    Returns:
        The model; ``model.problem.solve(solver=...)`` then :func:`model_result`.

    Raises:
        InvalidInputError: As :func:`~rbctrl.synthesis.lmi.synthesize` for bad vertices or options.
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
    C, D = weights.matrices(vs[0].n)
    s_w = max(float(np.abs(v.B1).max()) for v in vs) or 1.0
    parts = _model(vs, region, C, D, k_bound, region_vertices, REGION_MARGIN)
    return LmiModel(
        **parts,
        s_w=s_w,
        vertices=vs,
        region=region,
        weights=weights,
        mode=mode,
        k_bound=k_bound,
        region_vertices=region_vertices,
    )


def _program_x(prog, W, Z, mu, t, s_w) -> np.ndarray:
    """The IPM's variables of a cvxpy solution: μ_s = μ/s_w², W̃ = μ_sW, Z̃ = μ_sZ, t̃ = μ_st."""
    x = np.zeros(prog.nx)
    mu = mu / s_w**2
    o, size = prog.offsets["W"]
    r, c = np.triu_indices(W.shape[0])
    order = np.lexsort((r, c))  # the program's column-wise upper triangle
    x[o : o + size] = (mu * W)[r[order], c[order]]
    o, size = prog.offsets["Z"]
    x[o : o + size] = (mu * Z).ravel()
    x[prog.offsets["mu"][0]] = mu
    if "t" in prog.offsets:
        x[prog.offsets["t"][0]] = mu * t
    return x


def solve_as_sdp(problem_spec, region_vertices: str, margin: float, prog, name: str, options):
    """Solve the cvxpy model of a :func:`~rbctrl.synthesis.lmi.synthesize` problem with cvxpy.

    Args:
        problem_spec: The checked problem (vertices, region, C, D, k_bound, s_w).
        name: cvxpy solver name.
        options: Keyword arguments of ``cvxpy.Problem.solve``.

    Returns:
        An :class:`rbctrl.synthesis._sdp.SdpSolution` in the variables of ``prog``.
    """
    p = problem_spec
    parts = _model(p.vertices, p.region, p.C, p.D, p.k_bound, region_vertices, margin)
    t0 = time.perf_counter()
    parts["problem"].solve(solver=name, **dict(options or {}))
    return _solution(parts["problem"], prog, parts, p.s_w, name, time.perf_counter() - t0)


def _solution(problem, prog, parts, s_w, name, elapsed) -> _sdp.SdpSolution:
    raw = str(problem.status)
    status = _STATUS.get(raw, raw)
    if parts["mu"].value is None or parts["W"].value is None:
        x = np.full(prog.nx, np.nan)
    else:
        t = None if parts["t"] is None else float(parts["t"].value)
        W, Z, mu = parts["W"].value, parts["Z"].value, float(parts["mu"].value)
        x = _program_x(prog, W, Z, mu, t, s_w)
    iters = problem.solver_stats.num_iters if problem.solver_stats is not None else 0
    return _sdp.SdpSolution(x, status, f"cvxpy:{name}", int(iters or 0), elapsed, raw)


def model_result(model: LmiModel, *, lmi_tol: float | None = None) -> SynthesisResult:
    """The verified design of a solved :class:`LmiModel`, as :func:`synthesize` returns it.

    The answer is accepted as by the default path
    (:func:`rbctrl.synthesis._acceptance.accept_answer`): μ raised, if needed, to one at which
    every H∞ block holds with the returned W, Z, every other base block within ``lmi_tol``
    (default :data:`rbctrl.synthesis.problem.LMI_TOL`); then the gain K = ZW⁻¹ (Eq. (36)) is checked
    independently (H∞ norm of every vertex ≤ γ(1 + 1e-4), poles in the region). Added
    constraints are the solver's business; the base program is re-checked here.

    Raises:
        InfeasibleError: The solver reports the (possibly extended) program infeasible.
        SolverError: Not solved, or the solution fails a check.
    """
    tol = LMI_TOL if lmi_tol is None else lmi_tol
    C, D = model.weights.matrices(model.vertices[0].n)
    t0 = time.perf_counter()
    prog, _ = build_program(
        model.vertices, model.region, C, D, model.k_bound, model.s_w,
        model.region_vertices, REGION_MARGIN,
    )  # fmt: skip
    compile_time = time.perf_counter() - t0
    pr = model.problem
    parts = {"W": model.W, "Z": model.Z, "mu": model.mu, "t": model.t}
    solver_name = (pr.solver_stats.solver_name if pr.solver_stats is not None else None) or "?"
    stats_time = pr.solver_stats.solve_time if pr.solver_stats is not None else None
    sol = _solution(pr, prog, parts, model.s_w, solver_name, float(stats_time or 0.0))
    if sol.status == "infeasible":
        raise InfeasibleError(
            f"the cvxpy model is infeasible ({solver_name})",
            region=model.region,
            weights=model.weights,
            k_bound=model.k_bound,
        )
    x, margin, why = accept_answer(prog, sol, model.mode, model.vertices[0].n, tol, MU_REPAIR_RTOL)
    if x is None:
        raise SolverError(f"cvxpy {why}", attempts=(f"{sol.solver}:{sol.status}:refused",))
    res = certify_solution(
        prog, x, model.vertices, region=model.region, C=C, D=D, s_w=model.s_w,
        mode=model.mode, margin=margin,
        region_rtol=1e-6 if model.region_vertices == "all" else np.inf,
    )  # fmt: skip
    return SynthesisResult(
        **res,
        vertices=model.vertices,
        solver=sol.solver,
        status=sol.status,
        compile_time=compile_time,
        solve_time=sol.solve_time,
        region=model.region,
        weights=model.weights,
        mode=model.mode,
        iterations=sol.iterations,
        attempts=(f"{sol.solver}:{sol.status}",),
        region_vertices=model.region_vertices,
    )
