# ruff: noqa: B007, B023  (the IPM closures are called within the iteration that defines them)
"""Block-diagonal LMI programs and the SDP back-ends that solve them (private).

A program is ``min c^T x`` subject to ``F_b(x) = F_b0 + Σ_k x_k F_bk ⪯ 0`` for a list of
symmetric blocks b. Three back-ends share that description:

* ``"IPM"`` — a primal-dual path-following method with Nesterov–Todd scaling and a
  Mehrotra predictor–corrector (Todd, Toh & Tütüncü 1998). With few variables (a few
  hundred) and many small blocks, forming the Schur complement
  :math:`M_{kl} = \\sum_b \\langle F_{bk}, W_b F_{bl} W_b \\rangle` with dense BLAS costs far
  less than a sparse LDLᵀ of the full KKT system, which is what general conic solvers do.
* ``"CLARABEL"`` — Clarabel's native API (``PSDTriangleConeT``).
* ``"SCS"`` — SCS's native API.

Every solution is re-checked by :func:`block_margins` (largest eigenvalue of each block).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

__all__ = ["LmiProgram", "SdpSolution", "block_margins", "solve"]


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
        self._vars = variables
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
        self.blocks: list[tuple[np.ndarray, np.ndarray]] = []
        self.labels: list[str] = []

    def add(self, label: str, fn: Callable[[dict[str, np.ndarray]], np.ndarray]) -> None:
        """Append the block ``fn(x) ⪯ 0`` (``fn`` must be affine and symmetric)."""
        t = np.asarray(fn(self.basis), dtype=float)
        f0 = t[-1].copy()
        fk = t[:-1] - f0
        self.blocks.append((0.5 * (f0 + f0.T), 0.5 * (fk + fk.transpose(0, 2, 1))))
        self.labels.append(label)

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


def _ipm(prog: LmiProgram, c: np.ndarray, tol: float, max_iter: int) -> tuple[np.ndarray, str, int]:
    """Infeasible primal-dual NT path following; standard form of SDPT3 (Toh et al. 1999).

    Dual (ours): max bᵀy, S = C − Σ y_k A_k ⪰ 0 with y = x, b = −c, A_k = F_k, C = −F_0.
    Primal: min ⟨C, X⟩, ⟨A_k, X⟩ = b_k, X ⪰ 0.
    """
    b = -c
    A = [fk for _, fk in prog.blocks]
    Avec = [sp.csr_matrix(a.reshape(a.shape[0], -1)) for a in A]
    AvecT = [a.T.tocsr() for a in Avec]
    C = [-f0 for f0, _ in prog.blocks]
    dims = [f0.shape[0] for f0, _ in prog.blocks]
    nu = float(sum(dims))
    anorm = max(np.linalg.norm(a, axis=(1, 2)).max() for a in A)
    xi = max(10.0, np.sqrt(max(dims)), (1.0 + np.abs(b).max()) / (1.0 + anorm))
    eta = max(10.0, np.sqrt(max(dims)), max(np.linalg.norm(cc) for cc in C), anorm)
    X = [np.eye(d) * xi for d in dims]
    S = [np.eye(d) * eta for d in dims]
    best = (np.inf, None, "max_iter")
    y = np.zeros(prog.nx)
    normb = 1.0 + np.linalg.norm(b)
    normC = 1.0 + np.sqrt(sum(np.sum(cc * cc) for cc in C))

    def aop(mats: list[np.ndarray]) -> np.ndarray:
        return sum(av @ m.ravel() for av, m in zip(Avec, mats))

    def atop(v: np.ndarray) -> list[np.ndarray]:
        return [(at @ v).reshape(f0.shape) for at, (f0, _) in zip(AvecT, prog.blocks)]

    def step(M: np.ndarray, D: np.ndarray) -> float:
        L = np.linalg.cholesky(M)
        Li = sla.solve_triangular(L, D, lower=True)
        Li = sla.solve_triangular(L, Li.T, lower=True)
        lam = np.linalg.eigvalsh(0.5 * (Li + Li.T))[0]
        return np.inf if lam >= 0 else -1.0 / lam

    status = "max_iter"
    it = 0
    for it in range(1, max_iter + 1):
        aty = atop(y)
        Rd = [cc - s - t for cc, s, t in zip(C, S, aty)]
        Rp = b - aop(X)
        gap = sum(np.sum(x * s) for x, s in zip(X, S))
        mu = gap / nu
        pobj = sum(np.sum(cc * x) for cc, x in zip(C, X))
        dobj = b @ y
        relgap = gap / (1e-300 + abs(pobj) + abs(dobj))
        pinf = np.linalg.norm(Rp) / normb
        dinf = np.sqrt(sum(np.sum(r * r) for r in Rd)) / normC
        if dinf < 1e-10 and pinf < 1e-7 and relgap < best[0]:
            best = (relgap, y.copy(), "optimal" if relgap < tol else "inaccurate")
        if relgap < tol and pinf < 1e-7 and dinf < 1e-10:
            status = "optimal"
            break
        if not np.all(np.isfinite(y)) or np.linalg.norm(y) > 1e12 * (1 + np.linalg.norm(c)):
            status = "diverged"
            break
        Wn, Sinv = [], []
        M = np.zeros((prog.nx, prog.nx))
        try:
            factors = [(np.linalg.cholesky(xb), np.linalg.cholesky(sb)) for xb, sb in zip(X, S)]
        except np.linalg.LinAlgError:
            status = "numerical_error"
            break
        for (Lx, Ls), Sb, Ab, Av in zip(factors, S, A, Avec):
            U, sig, _ = np.linalg.svd(Lx.T @ Ls)
            G = Lx @ (U / np.sqrt(sig))
            Wb = G @ G.T
            Wn.append(Wb)
            Sinv.append(sla.cho_solve((Ls, True), np.eye(Sb.shape[0])))
            d = Wb.shape[0]
            T = (Ab.reshape(-1, d) @ Wb).reshape(-1, d, d).transpose(0, 2, 1).reshape(-1, d) @ Wb
            M += Av @ T.reshape(Av.shape[0], -1).T
        M = 0.5 * (M + M.T)
        try:
            cf = sla.cho_factor(M + 1e-14 * np.trace(M) / prog.nx * np.eye(prog.nx))
        except np.linalg.LinAlgError:
            status = "numerical_error"
            break
        WRW = [w @ r @ w for w, r in zip(Wn, Rd)]

        def direction(H: list[np.ndarray]):
            rhs = Rp - aop(H) + aop(WRW)
            dy = sla.cho_solve(cf, rhs)
            dS = [r - t for r, t in zip(Rd, atop(dy))]
            dX = [h - w @ s @ w for h, w, s in zip(H, Wn, dS)]
            dX = [0.5 * (d + d.T) for d in dX]
            return dy, dX, dS

        def lengths(dX, dS):
            ap = min(1.0, 0.98 * min(step(x, d) for x, d in zip(X, dX)))
            ad = min(1.0, 0.98 * min(step(s, d) for s, d in zip(S, dS)))
            return ap, ad

        try:
            dy, dX, dS = direction([-x for x in X])
            ap, ad = lengths(dX, dS)
            newgap = sum(
                np.sum((x + ap * dx) * (s + ad * ds)) for x, dx, s, ds in zip(X, dX, S, dS)
            )
            sigma = min(1.0, max(0.0, newgap / gap) ** 3)
            H = []
            for x, si, dx, ds in zip(X, Sinv, dX, dS):
                corr = dx @ ds @ si
                H.append(sigma * mu * si - x - 0.5 * (corr + corr.T))
            dy, dX, dS = direction(H)
            ap, ad = lengths(dX, dS)
        except np.linalg.LinAlgError:
            status = "numerical_error"
            break
        X = [x + ap * d for x, d in zip(X, dX)]
        S = [s + ad * d for s, d in zip(S, dS)]
        y = y + ad * dy
    if status != "optimal" and best[1] is not None:
        return best[1], best[2] if best[2] == "optimal" else "inaccurate", it
    return y, status, it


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


def solve(prog: LmiProgram, c: np.ndarray, solver: str, options: dict | None = None) -> SdpSolution:
    """Minimise cᵀx over the program's LMIs with one back-end ("IPM", "CLARABEL", "SCS").

    Statuses are normalised to "optimal", "inaccurate", "infeasible", "unbounded",
    "max_iter" or the back-end's own word; the raw status is kept.
    """
    opts = dict(options or {})
    t0 = time.perf_counter()
    if solver == "IPM":
        x, status, it = _ipm(prog, c, opts.pop("tol", 1e-8), opts.pop("max_iter", 100))
        return SdpSolution(x, status, solver, it, time.perf_counter() - t0, status)
    if solver == "CLARABEL":
        import clarabel

        Am, bv, dims = _stack(prog, lower=False)
        st = clarabel.DefaultSettings()
        st.verbose = False
        st.direct_solve_method = "faer"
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
        x = np.array(sol.x, dtype=float)
        return SdpSolution(x, status, solver, int(sol.iterations), time.perf_counter() - t0, raw)
    if solver == "SCS":
        import scs

        Am, bv, dims = _stack(prog, lower=True)
        settings = {"verbose": False, "eps_abs": 1e-9, "eps_rel": 1e-9, "max_iters": 200000}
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
