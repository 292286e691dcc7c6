"""``rbctrl demo``: the paper's whole case study, end to end, into one folder.

Table 1 → Monte Carlo → Tables 2–4 → polytope and coverage → K and γ with the
certificate → PD and the paper's K → the four experiments → figures → ``report.html``,
``animation.html``, ``results.json``, ``design.json``, ``figures/*.png``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from rbctrl.control.paper import TABLE1, TABLE2, TABLE3, TABLE4
from rbctrl.core.io import write_json
from rbctrl.outputs.report import Section, matrix_html, table_html, write_report
from rbctrl.uncertainty.reproduction import paper_reading_tables
from rbctrl.workflow.design import run_design
from rbctrl.workflow.pipeline import run_uncertainty
from rbctrl.workflow.runner import run_animate, run_simulate

__all__ = ["run_demo"]

DEPARTURES = [
    "Polytope: the paper's two vertices (Eqs. 37-38, element-wise max and min) contain "
    "none of the sampled models; rbctrl's default is a box over the entries of (eta, phi) "
    "that vary, which contains them (coverage above).",
    "LMI: Eq. (35) with C = I, D = 0 has no finite optimum (gamma -> 0 only as |K| -> inf); "
    "rbctrl adds a control penalty z = [x; rho u] and Chilali-Gahinet pole regions.",
]


def _spread(bounds: dict) -> np.ndarray:
    return np.asarray(bounds["max"], dtype=float) - np.asarray(bounds["min"], dtype=float)


def tables_departure(bounds: dict) -> str:
    """The sentence on Tables 2-3, with the ratios measured in this run (RR arm only).

    η: the median over entries of (our spread of η − I) / (Table 2's spread); λ: our
    largest |λ| [rad/s²] over Table 3's largest |entry|, as an order of magnitude.
    """
    eta = _spread(bounds["eta"]) / np.maximum(_spread(TABLE2), 1e-300)
    lam = np.max(np.abs([bounds["lambda"]["min"], bounds["lambda"]["max"]]))
    lam_paper = np.max(np.abs([TABLE3["min"], TABLE3["max"]]))
    orders = np.log10(lam / lam_paper)
    return (
        f"Tables 2-3: with Eq. (15) read literally (xi standard normal) eta spreads "
        f"{np.median(eta[_spread(TABLE2) > 0]):.2g}x as wide as Table 2 (median over entries) "
        f"and max|lambda| = max|M^-1 (h - h_hat)| is {orders:.2g} orders of magnitude above "
        f"Table 3's; the 'paper reading' columns (sigma as a bound; gravity-only torque "
        f"without M^-1) reproduce them."
    )


def _say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _bounds_rows(ours: dict, paper: dict | None, reading: dict | None) -> list[list]:
    rows = []
    lo = np.asarray(ours["min"])
    for idx in np.ndindex(lo.shape):
        name = "".join(str(i + 1) for i in idx)
        row = [name, float(lo[idx]), float(np.asarray(ours["max"])[idx])]
        if reading is not None:
            row += [float(reading["min"][idx]), float(reading["max"][idx])]
        if paper is not None:
            row += [float(paper["min"][idx]), float(paper["max"][idx])]
        rows.append(row)
    return rows


def run_demo(
    *,
    robot: str = "rr_planar",
    quick: bool = False,
    out: str | os.PathLike[str] = "rbctrl-out",
    seed: int = 0,
    executor=None,
) -> Path:
    """Run the case study and write the report folder; returns the folder."""
    quick = quick or bool(os.environ.get("RBCTRL_QUICK"))
    out = Path(out)
    t0 = time.perf_counter()
    n_par, n_st = (200, 50) if quick else (1000, 100)
    _say(f"[1/5] Monte Carlo of the error models: {n_par} parameter samples x {n_st} states")
    unc = run_uncertainty(robot, n_parameters=n_par, n_states=n_st, seed=seed, verbose=True)
    is_rr = unc.robot.name == "rr_planar"
    _say("[2/5] polytope and robust H-infinity synthesis (LMI)")
    design = run_design(unc.robot, unc=unc, seed=seed, out=out / "design.json")
    _say(design.summary())
    _say("[3/5] experiments: step, circle, disturbance, Monte Carlo")
    sim = run_simulate(
        out / "design.json",
        quick=quick,
        plants=6 if quick else 20,
        seed=seed,
        out=out,
        verbose=True,
        executor=executor,
    )
    _say("[4/5] animation")
    anim = run_animate(out, out / "animation.html")
    _say("[5/5] report")
    sections = _sections(unc, design, sim, is_rr, out)
    res = design.result
    summary = {
        "robot": f"{unc.robot.name} ({unc.robot.nv} joints)",
        "gamma (LMI bound)": f"{res.gamma:.4g}",
        "certified": "yes" if design.certified() else "NO",
        "polytope": f"{design.polytope.method}, {len(design.polytope.vertices)} vertices, "
        f"coverage {100 * design.coverage:.1f} %",
        "claims holding": ", ".join(
            f"{k}: {'yes' if c['holds'] else 'no'} (x{c['ratio']:.3g})"
            for k, c in sim.results["claims"].items()
        ),
        "run time": f"{time.perf_counter() - t0:.1f} s" + (" (quick)" if quick else ""),
    }
    write_report(
        out / "report.html",
        f"rbctrl report — robust H∞ computed torque, {unc.robot.name}",
        sections,
        summary=summary,
        animation="animation.html",
    )
    write_json(out / "demo.json", {"summary": summary, "animation_bytes": anim.size_bytes})
    _say(f"done in {time.perf_counter() - t0:.1f} s: {out / 'report.html'}")
    return out


def _sections(unc, design, sim, is_rr: bool, out: Path) -> list[Section]:
    robot, res = unc.robot, design.result
    secs = []
    s = Section("Table 1 — uncertain parameters (Eq. 15)")
    header = ["parameter", "mean", "sigma [%]"] + (["paper mean", "paper sigma [%]"] * is_rr)
    rows = []
    for p in unc.spec.parameters:
        row = [p.name, p.mean, p.sigma_percent]
        if is_rr:
            row += list(TABLE1.get(p.name, (float("nan"), float("nan"))))
        rows.append(row)
    secs.append(s.table(header, rows))

    bounds = unc.samples.bounds()
    reading = paper_reading_tables(robot, unc.spec) if is_rr else None
    s = Section("Tables 2-4 — Monte Carlo bounds of eta, lambda, phi")
    s.text(
        f"{unc.samples.n_parameter_samples} Latin-Hypercube parameter samples x "
        f"{unc.samples.n_state_samples} states, seed {unc.samples.seed}. max|lambda| / "
        f"max row-sum|phi| = {unc.samples.lambda_ratio():.3g} (Eq. 14 assumes << 1)."
    )
    spec = [("eta", TABLE2, "eta"), ("lambda", TABLE3, "lambda_torque"), ("phi", TABLE4, None)]
    for key, paper, rkey in spec:
        head = ["entry", "min (ours)", "max (ours)"]
        rd = reading[rkey] if (reading is not None and rkey) else None
        if rd is not None:
            head += ["min (paper reading)", "max (paper reading)"]
        if is_rr:
            head += ["min (paper)", "max (paper)"]
        s.raw(f"<h3>{key}</h3>")
        s.table(head, _bounds_rows(bounds[key], paper if is_rr else None, rd))
    secs.append(s)

    s = Section("Polytope and coverage")
    s.text(f"Default: {design.polytope.description}.")
    s.table(
        ["method", "vertices", f"coverage of {len(unc.fresh.eta)} fresh samples"],
        [[m, unc.n_vertices[m], c] for m, c in unc.coverage.items()],
    )
    secs.append(s)

    s = Section("Robust H∞ design (Eq. 35 with pole regions)")
    s.text(
        f"gamma = {res.gamma:.5g}; solver {res.solver} ({res.status}), compile "
        f"{res.compile_time:.2f} s, solve {res.solve_time:.2f} s; region {res.region}; "
        f"weights {res.weights}."
    )
    s.raw("<p>K (u = −K x, x = [e; ė]):</p>" + matrix_html(res.K, 6))
    chk = design.check
    s.table(
        ["certificate", "value"],
        [
            ["max independent vertex H∞ norm", float(np.max(res.hinf_norms))],
            ["LMI gamma", res.gamma],
            ["fresh plants checked", chk.n],
            ["fresh plants stable", chk.stable_fraction],
            ["fresh plants within gamma", chk.within_gamma_fraction],
            [
                "max real part of a closed-loop pole",
                float(np.max([p.real.max() for p in res.poles])),
            ],
            ["certified", design.certified()],
        ],
    )
    s.table(
        ["gain", "gamma on the same polytope (max vertex norm)"],
        [["rbctrl H∞", float(np.max(res.hinf_norms))]]
        + [[k, b["gamma"]] for k, b in design.baselines.items()],
    )
    secs.append(s)

    s = Section("Experiments (Section 6.2)")
    figures = {
        "step": [("step.png", "Fig. 3 — step response")],
        "circle": [("circle.png", "Fig. 4 — circular path and polar tracking error")],
        "disturbance": [
            ("disturbance_error.png", "Fig. 5 — joint error under tau_d = 1 N·m"),
            ("disturbance_torque.png", "Fig. 6 — joint torque under tau_d"),
        ],
        "monte_carlo": [("monte_carlo.png", "Fig. 7 — dispersion under 1 % mass variation")],
    }
    for name, body in sim.results["experiments"].items():
        s.raw(f"<h3>{name}</h3>")
        ctrls = [c for c in body if c != "settings"]
        keys = [k for k in body[ctrls[0]] if not isinstance(body[ctrls[0]][k], dict)]
        rows = [[k] + [_fmt(body[c][k]) for c in ctrls] for k in keys]
        s.raw(table_html(["metric"] + ctrls, rows))
        for fname, cap in figures.get(name, []):
            if (out / "figures" / fname).is_file():
                s.figure(out / "figures" / fname, cap)
    secs.append(s)

    s = Section("The paper's claims, measured")
    s.table(
        ["claim", "metric", "PD", "H∞", "PD / H∞", "holds"],
        [
            [k, c["metric"], c["pd"], c["hinf"], c["ratio"], c["holds"]]
            for k, c in sim.results["claims"].items()
        ],
    )
    secs.append(s)
    s = Section("Where rbctrl departs from the paper")
    for d in DEPARTURES + ([tables_departure(bounds)] if is_rr else []):
        s.text(d)
    secs.append(s)
    return secs


def _fmt(v):
    if isinstance(v, list):
        return ", ".join("—" if x is None else f"{x:.4g}" for x in v)
    return "—" if v is None else v
