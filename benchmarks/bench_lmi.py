"""LMI benchmark problems and timings for ``benchmarks/run.py``: default path against Clarabel.

Problems: :func:`synthetic_vertices` (arm-like, any n) and :func:`rr_box_vertices` (the
paper's RR arm, closed form). In :func:`benchmark_rows` both sides solve the same program
(:func:`rbctrl.synthesis._program.build_program`, region at every vertex) and pass the same
independent checks; the baseline is Clarabel on it, which is how
:func:`rbctrl.synthesis.lmi.synthesize` solved it before the structured IPM.
"""

from __future__ import annotations

import itertools

import numpy as np

from rbctrl.polytope.build import Vertex, error_model
from rbctrl.synthesis.lmi import synthesize

__all__ = ["benchmark_lmi", "benchmark_rows", "rr_box_vertices", "rr_mass", "synthetic_vertices"]

#: The paper's RR arm (Section 6): link masses [kg] and lengths [m], point masses at the tips.
RR_MASSES = (0.2504, 0.2498)
RR_LENGTHS = (0.25, 0.25)


def rr_mass(theta2: float, m1: float = RR_MASSES[0], m2: float = RR_MASSES[1]) -> np.ndarray:
    """Inertia matrix [kg·m²] of the RR arm with point masses m1, m2 [kg] at the link tips.

    :math:`M_{11} = m_1l_1^2 + m_2(l_1^2 + l_2^2 + 2l_1l_2\\cos θ_2)`,
    :math:`M_{12} = m_2(l_2^2 + l_1l_2\\cos θ_2)`, :math:`M_{22} = m_2l_2^2`, at θ2 [rad].
    """
    l1, l2 = RR_LENGTHS
    c = np.cos(theta2)
    m11 = m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c)
    m12 = m2 * (l2**2 + l1 * l2 * c)
    return np.array([[m11, m12], [m12, m2 * l2**2]])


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


def rr_box_vertices() -> list[Vertex]:
    """64 vertices: a box over φ11, φ12 = φ21, φ22 (θ2 ∈ [0, π], padded by 1 %) and over
    η11, η21, η22 ∈ [1, 0, 1] ± 2e-3 — the shape of the default RR polytope, in closed form."""
    phis = np.array([np.linalg.inv(rr_mass(t)) for t in np.linspace(0.0, np.pi, 721)])
    lo, hi = phis.min(axis=0), phis.max(axis=0)
    pad = 0.01 * (hi - lo)
    lo, hi = lo - pad, hi + pad
    e = 2e-3
    return [
        error_model(np.array([[e11, 0.0], [e21, e22]]), np.array([[p11, p12], [p12, p22]]))
        for p11, p12, p22, e11, e21, e22 in itertools.product(
            (lo[0, 0], hi[0, 0]),
            (lo[0, 1], hi[0, 1]),
            (lo[1, 1], hi[1, 1]),
            (1 - e, 1 + e),
            (-e, e),
            (1 - e, 1 + e),
        )
    ]


def benchmark_lmi(n: int, n_vertices: int, seed: int = 0, **kwargs) -> dict:
    """Time one default design on :func:`synthetic_vertices` (compile and solve separate).

    ``kwargs`` go to :func:`rbctrl.synthesis.lmi.synthesize`; times are in [s].
    """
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


def _run(vertices, **kwargs) -> dict:
    res = synthesize(vertices, **kwargs)
    return {
        "compile_s": res.compile_time,
        "solve_s": res.solve_time,
        "status": res.status,
        "solver": res.solver,
        "iterations": res.iterations,
        "gamma": res.gamma,
    }


def benchmark_rows(quick: bool = False) -> list[dict]:
    """Rows "lmi_rr_seconds" (64 RR vertices) and "lmi_n7_16v_seconds" (n = 7, 16 vertices).

    ``value`` is the default path's solve time [s] (best of 3, or 1 run when ``quick``);
    ``baseline`` is Clarabel's on the same program in the same run, ``ratio`` their quotient.
    """
    rows = []
    problems = (
        ("lmi_rr_seconds", rr_box_vertices()),
        ("lmi_n7_16v_seconds", synthetic_vertices(7, 16, 0)),
    )
    for name, vs in problems:
        fast = min((_run(vs) for _ in range(1 if quick else 3)), key=lambda r: r["solve_s"])
        slow = _run(vs, solver="CLARABEL", fallback=False)
        rows.append(
            {
                "name": name,
                "value": fast["solve_s"],
                "unit": "s",
                "baseline": slow["solve_s"],
                "ratio": slow["solve_s"] / fast["solve_s"],
                "compile_s": fast["compile_s"],
                "solve_s": fast["solve_s"],
                "status": fast["status"],
                "solver": fast["solver"],
                "iterations": fast["iterations"],
                "gamma": fast["gamma"],
                "baseline_solver": slow["solver"],
                "baseline_status": slow["status"],
                "baseline_gamma": slow["gamma"],
            }
        )
    return rows
