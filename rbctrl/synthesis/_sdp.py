"""Block-diagonal LMI programs and the SDP back-ends that solve them (private).

A program is ``min c^T x`` subject to ``F_b(x) = F_b0 + Σ_k x_k F_bk ⪯ 0`` for a list of
symmetric blocks b. Three back-ends share that description:

* ``"IPM"`` — :func:`rbctrl.synthesis._ipm.ipm`, primal-dual path following with the Nesterov–Todd
  direction and Mehrotra's predictor–corrector (Todd, Toh & Tütüncü 1998) on the normal
  equations, whose matrix is assembled from the Kronecker structure of blocks given as
  terms (:meth:`LmiProgram.add_terms`). With ~200 variables and many PSD blocks of size
  14–35 this costs far less per iteration than an LDLᵀ of the full KKT system with a dense
  svec(d)×svec(d) scaling block per cone, which is what general conic solvers factor.
* ``"CLARABEL"`` — Clarabel's native API (``PSDTriangleConeT``).
* ``"SCS"`` — SCS's native API.

Every solution is re-checked by :func:`block_margins` (largest eigenvalue of each block).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from rbctrl.synthesis import _block_store
from rbctrl.synthesis._ipm import ipm

__all__ = [
    "LmiProgram",
    "SdpSolution",
    "block_margins",
    "check_options",
    "solve",
]


SOLVERS = ("IPM", "CLARABEL", "SCS")
_IPM_OPTIONS = frozenset({"tol", "max_iter"})
#: SCS 3 settings (https://www.cvxgrp.org/scs/api/settings.html).
_SCS_OPTIONS = frozenset(
    {
        "normalize",
        "scale",
        "adaptive_scale",
        "rho_x",
        "max_iters",
        "eps_abs",
        "eps_rel",
        "eps_infeas",
        "alpha",
        "time_limit_secs",
        "verbose",
        "acceleration_lookback",
        "acceleration_interval",
        "write_data_filename",
        "log_csv_filename",
        "warm_start",
    }
)


def _tri(d: int, lower: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row, column indices and √2 scaling of a column-wise triangle of a d×d matrix."""
    if lower:
        idx = [(i, j) for j in range(d) for i in range(j, d)]
    else:
        idx = [(i, j) for j in range(d) for i in range(j + 1)]
    rows = np.array([p[0] for p in idx])
    cols = np.array([p[1] for p in idx])
    return rows, cols, np.where(rows == cols, 1.0, np.sqrt(2.0))


@dataclass(frozen=True)
class SdpSolution:
    """Raw solver output: x, a normalised status, solver name, iterations, time [s]."""

    x: np.ndarray
    status: str
    solver: str
    iterations: int
    solve_time: float
    raw_status: str
    info: str = ""
    extra: dict = field(default_factory=dict)


class LmiProgram:
    """Variables (symmetric or full matrices) and affine LMI blocks ``F(x) ⪯ 0``.

    Blocks are given as functions of a dict of *batched basis matrices*: each variable
    appears as an array of shape ``(nx + 1, *shape)`` whose slice k is the k-th basis
    element (the last slice is zero), so an affine function evaluated with NumPy
    broadcasting yields all ``F_bk`` at once and ``F_b0`` as its last slice.
    """

    def __init__(self, variables: list[tuple[str, tuple[int, int], bool]]) -> None:
        self.offsets: dict[str, tuple[int, int]] = {}
        off = 0
        for name, shape, sym in variables:
            size = shape[0] * (shape[0] + 1) // 2 if sym else shape[0] * shape[1]
            self.offsets[name] = (off, size)
            off += size
        self.nx = off
        self.variables = list(variables)
        self.basis: dict[str, np.ndarray] = {}
        for name, shape, sym in variables:
            o, size = self.offsets[name]
            arr = np.zeros((self.nx + 1, *shape))
            k = o + np.arange(size)
            if sym:
                r, c, _ = _tri(shape[0], lower=False)
                arr[k, r, c] = 1.0
                arr[k, c, r] = 1.0
            else:
                r, c = np.unravel_index(np.arange(size), shape)
                arr[k, r, c] = 1.0
            self.basis[name] = arr
        self._entries: dict[str, tuple[np.ndarray, np.ndarray, bool]] = {}
        for name, shape, sym in variables:
            if sym:
                r, c, _ = _tri(shape[0], lower=False)
            else:
                r, c = np.unravel_index(np.arange(shape[0] * shape[1]), shape)
            self._entries[name] = (np.asarray(r), np.asarray(c), sym)
        self.blocks: list[tuple[np.ndarray, np.ndarray]] = []
        self.labels: list[str] = []
        self.terms: list[list[tuple[str, np.ndarray, np.ndarray, int]] | None] = []

    def add(self, label: str, fn: Callable[[dict[str, np.ndarray]], np.ndarray]) -> None:
        """Append the block ``fn(x) ⪯ 0`` (``fn`` must be affine and symmetric)."""
        t = np.asarray(fn(self.basis), dtype=float)
        f0 = t[-1].copy()
        fk = t[:-1] - f0
        self.blocks.append((0.5 * (f0 + f0.T), 0.5 * (fk + fk.transpose(0, 2, 1))))
        self.labels.append(label)
        self.terms.append(None)

    def add_terms(
        self, label: str, f0: np.ndarray, terms: list[tuple[str, np.ndarray, np.ndarray, int]]
    ) -> None:
        """Append ``F0 + Σ_t sym(L_t (X_t ⊗ I_q) R_t^T) ⪯ 0`` with sym(Y) = Y + Yᵀ.

        Args:
            f0: Constant part, symmetric (d, d).
            terms: (variable name, L (d, r·q), R (d, c·q), q) with X_t of shape (r, c).
                The IPM builds its normal equations from this structure.
        """
        f0 = np.asarray(f0, dtype=float)
        key, store = None, _block_store.active()
        if store is not None:
            key = (
                tuple(self.variables),
                f0.shape,
                f0.tobytes(),
                tuple(
                    (
                        v,
                        np.shape(L),
                        np.asarray(L, float).tobytes(),
                        np.shape(R),
                        np.asarray(R, float).tobytes(),
                        q,
                    )
                    for v, L, R, q in terms
                ),
            )
            hit = store.get(key)
            if hit is not None:
                self.blocks.append(hit)
                self.labels.append(label)
                self.terms.append(
                    [(v, np.asarray(L, float), np.asarray(R, float), q) for v, L, R, q in terms]
                )
                return
        fk = np.zeros((self.nx, *f0.shape))
        for var, L, R, q in terms:
            o, size = self.offsets[var]
            rows, cols, sym = self._entries[var]
            d = f0.shape[0]
            L3 = np.asarray(L, float).reshape(d, -1, q)
            R3 = np.asarray(R, float).reshape(d, -1, q)
            # basis element k has a 1 at (rows_k, cols_k) (and its mirror when symmetric):
            # L (E ⊗ I_q) Rᵀ = Σ_t L[:, a q + t] R[:, b q + t]ᵀ over its entries (a, b)
            Y = np.einsum("ikt,jkt->kij", L3[:, rows], R3[:, cols])
            if sym:
                off = rows != cols
                Y[off] += np.einsum("ikt,jkt->kij", L3[:, cols[off]], R3[:, rows[off]])
            fk[o : o + size] += Y + np.swapaxes(Y, 1, 2)
        block = (0.5 * (f0 + f0.T), fk)
        if key is not None:
            block[0].flags.writeable = False
            fk.flags.writeable = False
            store[key] = block
        self.blocks.append(block)
        self.labels.append(label)
        self.terms.append(
            [(v, np.asarray(L, float), np.asarray(R, float), q) for v, L, R, q in terms]
        )

    def value(self, name: str, x: np.ndarray) -> np.ndarray:
        """The matrix value of variable ``name`` at the point x."""
        return np.tensordot(x, self.basis[name][:-1], axes=1)

    def evaluate(self, x: np.ndarray) -> list[np.ndarray]:
        """All blocks F_b(x)."""
        return [f0 + np.tensordot(x, fk, axes=1) for f0, fk in self.blocks]


def block_margins(prog: LmiProgram, x: np.ndarray) -> np.ndarray:
    """Largest eigenvalue of each block divided by its scale (‖F_b0‖ + Σ|x_k|‖F_bk‖)."""
    out = []
    for f0, fk in prog.blocks:
        f = f0 + np.tensordot(x, fk, axes=1)
        scale = np.linalg.norm(f0, 2) + np.abs(x) @ np.linalg.norm(fk, axis=(1, 2)) + 1e-300
        out.append(np.linalg.eigvalsh(f)[-1] / scale)
    return np.array(out)


def _stack(prog: LmiProgram, lower: bool) -> tuple[sp.csc_matrix, np.ndarray, list[int]]:
    """Rows ``b − A x = svec(−F(x))`` of every block, in a triangle convention."""
    rows_a, rows_b, dims = [], [], []
    for f0, fk in prog.blocks:
        d = f0.shape[0]
        r, cidx, sc = _tri(d, lower)
        rows_b.append(-f0[r, cidx] * sc)
        rows_a.append((fk[:, r, cidx] * sc).T)
        dims.append(d)
    return sp.csc_matrix(np.vstack(rows_a)), np.concatenate(rows_b), dims


_CLARABEL_STATUS = {"Solved": "optimal", "AlmostSolved": "inaccurate"}
_SCS_STATUS = {"solved": "optimal", "solved_inaccurate": "inaccurate"}


def check_options(solver: str, options: dict | None) -> None:
    """Raise ValueError for an unknown back-end or an option it does not have."""
    if solver not in SOLVERS:
        raise ValueError(f"unknown solver {solver!r}; expected 'IPM', 'CLARABEL' or 'SCS'")
    keys = set(options or {})
    if solver == "IPM":
        known = _IPM_OPTIONS
    elif solver == "SCS":
        known = _SCS_OPTIONS
    else:
        import clarabel

        st = clarabel.DefaultSettings()
        known = {k for k in keys if hasattr(st, k)}
    bad = sorted(keys - set(known))
    if bad:
        raise ValueError(f"unknown {solver} option(s) {bad}")


def solve(
    prog: LmiProgram,
    c: np.ndarray,
    solver: str,
    options: dict | None = None,
    time_limit: float = np.inf,
) -> SdpSolution:
    """Minimise cᵀx over the program's LMIs with one back-end ("IPM", "CLARABEL", "SCS").

    Statuses are normalised to "optimal", "inaccurate", "infeasible", "unbounded",
    "max_iter", "time_limit" or the back-end's own word; the raw status is kept.
    ``time_limit`` [s] is handed to the back-end (Clarabel ``time_limit``, SCS
    ``time_limit_secs``, the IPM checks it every iteration). Unknown options raise
    ValueError (:func:`check_options`).
    """
    check_options(solver, options)
    opts = dict(options or {})
    t0 = time.perf_counter()
    if solver == "IPM":
        with np.errstate(over="ignore", invalid="ignore"):
            x, status, it, extra = ipm(
                prog, c, opts.pop("tol", 1e-8), opts.pop("max_iter", 60), time_limit
            )
        info = ""
        if status == "infeasible":
            info = f"no solution with |x| <= {extra['radius']:.1e} (Farkas certificate)"
        return SdpSolution(x, status, solver, it, time.perf_counter() - t0, status, info, extra)
    if solver == "CLARABEL":
        import clarabel

        Am, bv, dims = _stack(prog, lower=False)
        st = clarabel.DefaultSettings()
        st.verbose = False
        st.direct_solve_method = "faer"
        if np.isfinite(time_limit):
            st.time_limit = float(time_limit)
        for k, v in opts.items():
            setattr(st, k, v)
        cones = [clarabel.PSDTriangleConeT(d) for d in dims]
        p = sp.csc_matrix((prog.nx, prog.nx))
        sol = clarabel.DefaultSolver(p, np.asarray(c, float), Am, bv, cones, st).solve()
        raw = str(sol.status).split(".")[-1]
        status = _CLARABEL_STATUS.get(raw, raw)
        if raw in ("PrimalInfeasible", "AlmostPrimalInfeasible"):
            status = "infeasible"
        elif raw in ("DualInfeasible", "AlmostDualInfeasible"):
            status = "unbounded"
        elif raw == "MaxIterations":
            status = "max_iter"
        elif raw == "MaxTime":
            status = "time_limit"
        x = np.array(sol.x, dtype=float)
        return SdpSolution(x, status, solver, int(sol.iterations), time.perf_counter() - t0, raw)
    if solver == "SCS":
        import scs

        Am, bv, dims = _stack(prog, lower=True)
        settings = {"verbose": False, "eps_abs": 1e-9, "eps_rel": 1e-9, "max_iters": 200000}
        if np.isfinite(time_limit):
            settings["time_limit_secs"] = float(time_limit)
        settings.update(opts)
        data = {"A": Am, "b": bv, "c": np.asarray(c, float)}
        out = scs.SCS(data, {"s": dims}, **settings).solve()
        raw = out["info"]["status"]
        status = _SCS_STATUS.get(raw, raw)
        if raw.startswith("infeasible"):
            status = "infeasible"
        elif raw.startswith("unbounded"):
            status = "unbounded"
        x = np.asarray(out["x"], dtype=float)
        return SdpSolution(
            x, status, solver, int(out["info"]["iter"]), time.perf_counter() - t0, raw
        )
    raise ValueError(f"unknown solver {solver!r}; expected 'IPM', 'CLARABEL' or 'SCS'")
