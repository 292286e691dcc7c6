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

Layout: :class:`~rbctrl.weights.Weights` in :mod:`rbctrl.weights`; the result and its
independent checks in :mod:`rbctrl.synthesis_result`; the program in :mod:`rbctrl._program`;
:func:`synthetic_vertices`, :func:`benchmark_lmi` and :func:`benchmark_rows` in
:mod:`rbctrl.synthesis_benchmarks`. All are importable from here as before.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from rbctrl import _sdp
from rbctrl._acceptance import accept_answer, prove_infeasible
from rbctrl._program import build_program
from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.polytope import Vertex
from rbctrl.regions import PoleRegion
from rbctrl.synthesis_result import (
    BLOWUP_GAIN,
    GainBlowupWarning,
    SynthesisResult,
    certify_solution,
)
from rbctrl.weights import DEFAULT_WEIGHTS, Weights

if TYPE_CHECKING:  # re-exported lazily by __getattr__ below
    from rbctrl.synthesis_benchmarks import benchmark_lmi, benchmark_rows, synthetic_vertices

__all__ = [
    "BLOWUP_GAIN",
    "DEFAULT_REGION",
    "DEFAULT_WEIGHTS",
    "FALLBACK",
    "LMI_TOL",
    "MU_REPAIR_RTOL",
    "REGION_MARGIN",
    "REGION_RTOL",
    "TIME_LIMIT",
    "GainBlowupWarning",
    "SynthesisResult",
    "Weights",
    "benchmark_lmi",
    "benchmark_rows",
    "synthesize",
    "synthetic_vertices",
]

#: Margin by which the region LMIs are tightened (keeps the poles strictly inside).
REGION_MARGIN = 1e-6
#: With ``region_vertices="nominal"``, vertex poles may leave the region by this much
#: (relative, :func:`rbctrl.regions.region_violation`) before the region is imposed at
#: every vertex instead.
REGION_RTOL = 1e-3
#: Largest normalised margin of a region or gain-bound block of an accepted answer (the
#: H∞ blocks must be strictly negative definite, see
#: :func:`rbctrl._acceptance.accept_answer`).
LMI_TOL = 1e-7
#: Largest relative raise of μ that turns a solver's answer into a verified one.
MU_REPAIR_RTOL = 1e-2
#: Wall-time cap of the whole solver chain of :func:`synthesize` [s] (each back-end is
#: given what is left; Clarabel needs about 25 s at n = 7 on a loaded 2-core machine).
TIME_LIMIT = 60.0
#: The next solver to try when one fails (``fallback=True``).
FALLBACK = {"IPM": "CLARABEL", "CLARABEL": "SCS", "SCS": None}

#: Re s < −1, |s| < 100 [rad/s] (see the module docstring).
DEFAULT_REGION = PoleRegion()

# Benchmarks and their problem generators live in rbctrl.synthesis_benchmarks, which
# imports this module; they are re-exported lazily (PEP 562) to keep the import one-way.
_BENCHMARK_NAMES = ("benchmark_lmi", "benchmark_rows", "synthetic_vertices")


def __getattr__(name: str):
    if name in _BENCHMARK_NAMES:
        from rbctrl import synthesis_benchmarks

        return getattr(synthesis_benchmarks, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
    time_limit: float = TIME_LIMIT,
) -> SynthesisResult:
    """Minimise γ over the polytope, Eq. (35) with regions; return the verified design.

    Whatever the solver and its status, acceptance is verification: the reported γ is
    :math:`s_w\\sqrt{μ}` for a μ at which every vertex's H∞ block of Eq. (35) has a
    negative largest eigenvalue (``eigvalsh``) with the returned W̃, Z̃ — the solver's μ,
    raised when needed by at most :data:`MU_REPAIR_RTOL` (``attempts`` then notes
    "mu_raised") — and every other block passes its margin
    (:func:`rbctrl._acceptance.accept_answer`). Then
    :func:`~rbctrl.synthesis_result.certify_solution` checks the independent H∞ norm of
    every vertex (≤ γ(1 + 1e-4)) and every vertex's closed-loop poles against the region.
    A solution failing a check, or whose K = Z̃W̃⁻¹ cannot be formed (singular W̃), or a
    back-end that crashes, counts as a failed attempt and the next solver is tried.
    The default IPM detects infeasibility itself (Farkas certificate, :func:`rbctrl._ipm.ipm`,
    or when it does not converge the phase-one program of
    :func:`rbctrl._acceptance.prove_infeasible`).

    Args:
        vertices: Vertices (A, B_i, B1_i) of Eq. (21).
        region: LMI pole region (``None``: stability only).
        weights: Performance output weights (see :class:`~rbctrl.weights.Weights`).
        mode: "robust" (the defaults above) or "paper": Eq. (35) literally (C = I, D = 0,
            D1 = 0, no region); warns with :class:`GainBlowupWarning` if max|K| > 1e4.
        solver: "auto" (default: "IPM" in robust mode, "CLARABEL" in paper mode, whose
            program has no finite optimum), "IPM" (:mod:`rbctrl._ipm`), "CLARABEL" or "SCS".
        solver_options: Passed to the first solver only (e.g. ``{"max_iter": 3}``); an
            option that solver does not have raises InvalidInputError.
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
        time_limit: Wall-time cap [s] of the whole chain (every back-end gets what is
            left; a back-end skipped for lack of time is recorded in ``attempts``).

    Every vertex's own A_i, B_i, B1_i enter the program (Eq. (35) is affine in (A, B)).

    Raises:
        InfeasibleError: The LMIs have no solution for this region, weights and bound
            (``region``, ``weights``, ``k_bound`` and ``attempts`` attached).
        SolverError: No solver returned a solution that passes the re-checks within
            ``time_limit`` (``attempts`` attached).
        InvalidInputError: Bad vertices, mode, solver name or solver option.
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
    try:
        _sdp.check_options(solver, solver_options)
    except ValueError as exc:
        raise InvalidInputError(str(exc), value=solver) from exc
    if not time_limit > 0:
        raise InvalidInputError(f"time_limit must be > 0 [s], got {time_limit}", value=time_limit)
    deadline = time.perf_counter() + float(time_limit)
    C, D = weights.matrices(vs[0].n)
    s_w = max(float(np.abs(v.B1).max()) for v in vs) or 1.0
    problem = _Problem(vs, region, weights, mode, k_bound, C, D, s_w)
    attempts: list[str] = []
    try:
        return _solve(
            problem, region_vertices, solver, solver_options, fallback, attempts, deadline
        )
    except _RegionMissed:
        attempts.append("region_vertices:nominal->all")
        return _solve(problem, "all", solver, solver_options, fallback, attempts, deadline)


class _RegionMissed(Exception):
    """A "nominal" design has a vertex pole outside the region by more than REGION_RTOL."""


def _solve(
    p: _Problem,
    region_vertices: str,
    solver: str,
    options: dict | None,
    fallback: bool,
    attempts: list[str],
    deadline: float = np.inf,
) -> SynthesisResult:
    """Build the program once; try ``solver``, then its :data:`FALLBACK` chain, until an
    answer passes :func:`rbctrl._acceptance.accept_answer` and
    :func:`~rbctrl.synthesis_result.certify_solution`
    (``attempts`` grows by one entry per back-end called, crashes included), or the
    ``deadline`` (a :func:`time.perf_counter` value) passes."""
    t0 = time.perf_counter()
    prog, c = build_program(
        p.vertices, p.region, p.C, p.D, p.k_bound, p.s_w, region_vertices, REGION_MARGIN
    )
    compile_time = time.perf_counter() - t0
    name, opts, last_err = solver, options, None
    while name is not None:
        remaining = deadline - time.perf_counter()
        if remaining <= 0:
            attempts.append(f"{name}:skipped(time cap)")
            last_err = "the time cap of the solver chain was reached"
            break
        try:
            sol = _sdp.solve(prog, c, name, opts, time_limit=remaining)
        except Exception as exc:  # a back-end crash: recorded, then the next back-end
            sol, last_err = None, f"{name} raised {exc!r}"
            attempts.append(f"{name}:crashed({type(exc).__name__})")
        if sol is not None:
            attempts.append(f"{name}:{sol.status}")
            if name == "IPM" and sol.status not in ("optimal", "inaccurate", "infeasible"):
                proof = prove_infeasible(
                    p.vertices,
                    p.region,
                    p.C,
                    p.D,
                    p.k_bound,
                    p.s_w,
                    region_vertices,
                    REGION_MARGIN,
                    deadline - time.perf_counter(),
                )
                attempts.append(f"IPM:phase_one:{'infeasible' if proof else 'undecided'}")
                if proof:
                    sol = replace(sol, status="infeasible", info=proof)
            if sol.status == "infeasible":
                why = f"; {sol.info}" if sol.info else ""
                raise InfeasibleError(
                    f"LMIs infeasible for {p.describe()} ({name}{why})",
                    region=p.region,
                    weights=p.weights,
                    k_bound=p.k_bound,
                    attempts=tuple(attempts),
                )
            x, margin, why = accept_answer(
                prog, sol, p.mode, p.vertices[0].n, LMI_TOL, MU_REPAIR_RTOL
            )
            if x is None:
                last_err = f"{name}: {why}"
                if sol.status in ("optimal", "inaccurate"):
                    attempts[-1] += ":refused"
            else:
                if x is not sol.x:
                    attempts[-1] += f":{why}"
                try:
                    res = certify_solution(
                        prog,
                        x,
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
        name = FALLBACK.get(name) if fallback else None
        opts = {"eps_abs": 1e-9, "eps_rel": 1e-9} if name == "SCS" else None
    raise SolverError(
        f"no verified solution for {p.describe()}: {last_err}", attempts=tuple(attempts)
    )
