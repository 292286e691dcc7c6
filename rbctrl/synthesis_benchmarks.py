"""Timings of the LMI synthesis for ``benchmarks/run.py``: default path against plain Clarabel.

Both sides solve the same program (:func:`rbctrl._program.build_program`, region at every
vertex) and pass the same independent checks; the baseline is Clarabel on it, which is
how :func:`rbctrl.synthesis.synthesize` solved it before the structured IPM.
"""

from __future__ import annotations

import itertools

import numpy as np

from rbctrl.polytope import Vertex, error_model
from rbctrl.synthesis import synthesize, synthetic_vertices

__all__ = ["benchmark_rows", "rr_box_vertices"]

#: The paper's RR arm (Section 6): link masses [kg] and lengths [m], point masses at the tips.
RR_MASSES = (0.2504, 0.2498)
RR_LENGTHS = (0.25, 0.25)


def _rr_mass(theta2: float) -> np.ndarray:
    (m1, m2), (l1, l2) = RR_MASSES, RR_LENGTHS
    c = np.cos(theta2)
    m11 = m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c)
    m12 = m2 * (l2**2 + l1 * l2 * c)
    return np.array([[m11, m12], [m12, m2 * l2**2]])


def rr_box_vertices() -> list[Vertex]:
    """64 vertices: a box over φ11, φ12 = φ21, φ22 (θ2 ∈ [0, π], padded by 1 %) and over
    η11, η21, η22 ∈ [1, 0, 1] ± 2e-3 — the shape of the default RR polytope, in closed form."""
    phis = np.array([np.linalg.inv(_rr_mass(t)) for t in np.linspace(0.0, np.pi, 721)])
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
