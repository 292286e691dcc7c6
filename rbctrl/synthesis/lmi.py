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
Gahinet 1996) share the same W̃ (:mod:`rbctrl.synthesis.regions`). The disturbance is scaled by
s_w = max|B1| before solving (γ scales with it) to keep the data O(1).

Why not the paper's literal weights: with C = I, D = 0 and no region, γ → 0 only as
‖K‖ → ∞, so Eq. (35) has no finite optimum (``mode="paper"`` reproduces this and emits
:class:`GainBlowupWarning`). The defaults add a control penalty z = [x; ρu] with ρ = 0.01
(u is a commanded acceleration [rad/s²]: 100 rad/s² costs as much as 1 rad of error) and
the region Re s < −1, |s| < 100 [rad/s] (settling within ~4 s; poles well below typical
0.5–1 kHz torque-loop rates), which together give finite gains of the paper's order.

The default solver is the structured interior-point method of :mod:`rbctrl.synthesis._ipm`
(Clarabel and SCS as fall-backs); its speed against Clarabel is measured by
``benchmarks/run.py``.

Layout: :class:`~rbctrl.synthesis.weights.Weights` in :mod:`rbctrl.synthesis.weights`; the
result and its independent checks in :mod:`rbctrl.synthesis.result`; the program in
:mod:`rbctrl.synthesis._program`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rbctrl.core.threads import single_blas_thread
from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.polytope.build import Vertex
from rbctrl.synthesis import _sdp
from rbctrl.synthesis._program import build_program
from rbctrl.synthesis.regions import PoleRegion
from rbctrl.synthesis.result import (
    BLOWUP_GAIN,
    GainBlowupWarning,
    SynthesisResult,
    certify_solution,
)
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS, Weights

__all__ = [
    "BLOWUP_GAIN",
    "DEFAULT_REGION",
    "DEFAULT_WEIGHTS",
    "FALLBACK",
    "LMI_TOL",
    "REGION_MARGIN",
    "REGION_RTOL",
    "GainBlowupWarning",
    "SynthesisResult",
    "Weights",
    "synthesize",
]

#: Margin by which the region LMIs are tightened (keeps the poles strictly inside).
REGION_MARGIN = 1e-6
#: With ``region_vertices="nominal"``, vertex poles may leave the region by this much
#: (relative, :func:`rbctrl.synthesis.regions.region_violation`) before the region is
#: imposed at every vertex instead.
REGION_RTOL = 1e-3
#: Largest LMI margin at which an "inaccurate" solver answer is still accepted.
LMI_TOL = 1e-7
#: The next solver to try when one fails (``fallback=True``).
FALLBACK = {"IPM": "CLARABEL", "CLARABEL": "SCS", "SCS": None}

#: Re s < −1, |s| < 100 [rad/s] (see the module docstring).
DEFAULT_REGION = PoleRegion()


@dataclass(frozen=True)
class _Problem:
    """What :func:`synthesize` was asked, checked: z = Cx + Du and the scaling s_w of B1."""

    vertices: tuple[Vertex, ...]
    region: PoleRegion | None
    weights: Weights
    mode: str
    k_bound: float | None
    C: np.ndarray
    D: np.ndarray
    s_w: float

    def describe(self) -> str:
        return f"region={self.region}, weights={self.weights}, k_bound={self.k_bound}"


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


@single_blas_thread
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

    Whatever the solver, the answer is re-checked
    (:func:`~rbctrl.synthesis.result.certify_solution`): every LMI block's largest eigenvalue
    (``lmi_margin``), the independent H∞ norm of every vertex (≤ γ(1 + 1e-4)) and every
    vertex's closed-loop poles against the region; a solution failing a check, or whose
    K = Z̃W̃⁻¹ cannot be formed (singular W̃), counts as a failed attempt and the next solver
    is tried.

    Args:
        vertices: Vertices (A, B_i, B1_i) of Eq. (21).
        region: LMI pole region (``None``: stability only).
        weights: Performance output weights (see :class:`~rbctrl.synthesis.weights.Weights`).
        mode: "robust" (the defaults above) or "paper": Eq. (35) literally (C = I, D = 0,
            D1 = 0, no region); warns with :class:`GainBlowupWarning` if max|K| > 1e4.
        solver: "auto" (default: "IPM" in robust mode, "CLARABEL" in paper mode, whose
            program has no finite optimum), "IPM" (:mod:`rbctrl.synthesis._ipm`), "CLARABEL",
            "SCS", or "cvxpy" / "cvxpy:NAME": the open model of
            :mod:`rbctrl.synthesis.cvxpy_model` solved by cvxpy with solver NAME (default
            Clarabel), ``solver_options`` going to ``Problem.solve``; no fallback after it.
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
    C, D = weights.matrices(vs[0].n)
    s_w = max(float(np.abs(v.B1).max()) for v in vs) or 1.0
    problem = _Problem(vs, region, weights, mode, k_bound, C, D, s_w)
    attempts: list[str] = []
    try:
        return _solve(problem, region_vertices, solver, solver_options, fallback, attempts)
    except _RegionMissed:
        attempts.append("region_vertices:nominal->all")
        return _solve(problem, "all", solver, solver_options, fallback, attempts)


def _backend(p: _Problem, region_vertices: str, prog, c, name: str, opts) -> _sdp.SdpSolution:
    """One solver attempt: ``_sdp.solve``, or for "cvxpy[:SOLVER]" the open model of
    :mod:`rbctrl.synthesis.cvxpy_model` solved by cvxpy (default solver Clarabel), mapped
    onto ``prog``."""
    if name.lower() == "cvxpy" or name.lower().startswith("cvxpy:"):
        from rbctrl.synthesis import cvxpy_model

        cvx_name = name.partition(":")[2] or cvxpy_model.DEFAULT_CVXPY_SOLVER
        return cvxpy_model.solve_as_sdp(p, region_vertices, REGION_MARGIN, prog, cvx_name, opts)
    return _sdp.solve(prog, c, name, opts)


class _RegionMissed(Exception):
    """A "nominal" design has a vertex pole outside the region by more than REGION_RTOL."""


def _solve(
    p: _Problem,
    region_vertices: str,
    solver: str,
    options: dict | None,
    fallback: bool,
    attempts: list[str],
) -> SynthesisResult:
    """Build the program once; try ``solver``, then its :data:`FALLBACK` chain, until an
    answer passes :func:`~rbctrl.synthesis.result.certify_solution` (``attempts`` grows)."""
    t0 = time.perf_counter()
    prog, c = build_program(
        p.vertices, p.region, p.C, p.D, p.k_bound, p.s_w, region_vertices, REGION_MARGIN
    )
    compile_time = time.perf_counter() - t0
    name, opts, last_err = solver, options, None
    while name is not None:
        try:
            sol = _backend(p, region_vertices, prog, c, name, opts)
        except ValueError as exc:
            raise InvalidInputError(str(exc), value=name) from exc
        except Exception as exc:  # a back-end crash
            sol, last_err = None, f"{name} raised {exc!r}"
        if sol is not None:
            attempts.append(f"{name}:{sol.status}")
            if sol.status == "infeasible":
                raise InfeasibleError(
                    f"LMIs infeasible for {p.describe()} ({name})",
                    region=p.region,
                    weights=p.weights,
                    k_bound=p.k_bound,
                )
            finite = bool(np.all(np.isfinite(sol.x)))
            margin = float(_sdp.block_margins(prog, sol.x).max()) if finite else np.inf
            ok = sol.status == "optimal" or (sol.status == "inaccurate" and margin <= LMI_TOL)
            if p.mode == "paper":
                ok = ok or finite
            if ok:
                try:
                    res = certify_solution(
                        prog,
                        sol.x,
                        p.vertices,
                        region=p.region,
                        C=p.C,
                        D=p.D,
                        s_w=p.s_w,
                        mode=p.mode,
                        margin=margin,
                        region_rtol=1e-6 if region_vertices == "all" else np.inf,
                    )
                except SolverError as exc:
                    last_err = f"{name}: {exc}"
                    attempts[-1] += ":refused"
                else:
                    if res["region_violation"] > REGION_RTOL and region_vertices == "nominal":
                        raise _RegionMissed
                    return SynthesisResult(
                        **res,
                        vertices=p.vertices,
                        solver=sol.solver,
                        status=sol.status,
                        compile_time=compile_time,
                        solve_time=sol.solve_time,
                        region=p.region,
                        weights=p.weights,
                        mode=p.mode,
                        iterations=sol.iterations,
                        attempts=tuple(attempts),
                        region_vertices=region_vertices,
                    )
            else:
                last_err = f"{name} returned status {sol.raw_status!r}, LMI margin {margin:.2e}"
        name = FALLBACK.get(name) if fallback else None
        opts = {"eps_abs": 1e-9, "eps_rel": 1e-9} if name == "SCS" else None
    raise SolverError(
        f"no verified solution for {p.describe()}: {last_err}", attempts=tuple(attempts)
    )
