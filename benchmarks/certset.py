"""Issue 19's first "Done when": the set of a full design against the worst plant found.

Usage: python benchmarks/certset.py [--arms ur5,panda,xarm7] [--polytope auto]
[--baseline] [--quick] [--corpus NAME,...] [--json FILE]

For each arm one full design (``rbctrl.pipeline.design.run_design``) with the named set;
printed per arm: the set, its coverage on independent fresh draws with the 95 %
Clopper–Pearson interval, γ, the worst fresh-plant norm (independent parameter draws, each
at its worst state), the worst-case search's norm, γ over the larger of the two, and the
design's wall and CPU time. ``--baseline`` also runs the 16-vertex PCA box with cutting
planes (the default before issue 19's set; the side-by-side design time). ``--corpus``
adds quick designs of tests/corpus entries (loaded with the options their manifest states).
Quick designs use the quick demo's 200 × 50 samples.
The bar: coverage ≥ 99.9 % and γ/worst ≤ 1.5.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from pathlib import Path

import tomllib

from rbctrl.model.robot import Robot
from rbctrl.pipeline.design import run_design
from rbctrl.pipeline.uncertainty import run_uncertainty
from rbctrl.polytope.build import AUTO_PCA_VERTICES, build_polytope
from rbctrl.polytope.coverage import coverage
from rbctrl.synthesis.options import SynthesisOptions
from rbctrl.uncertainty.options import DEFAULT_SAMPLING, QUICK_SAMPLING

BAR_COVERAGE, BAR_RATIO = 0.999, 1.5


CORPUS = Path(__file__).resolve().parents[1] / "tests" / "corpus"


def corpus_robot(name: str) -> Robot:
    """The manifest entry ``name`` of tests/corpus, loaded with the options it states."""
    entries = tomllib.loads((CORPUS / "MANIFEST.toml").read_text())["entry"]
    e = next(x for x in entries if x["name"] == name)
    return Robot.from_urdf(
        CORPUS / e["urdf"],
        package_dirs=[CORPUS / d for d in e.get("package_dirs", [])] or None,
        locked_joints=e.get("lock") or None,
        tip=e.get("tip"),
        xacro_args=e.get("xacro_args") or None,
        name=name,
    )


def measure(arm: str | Robot, polytope: str, quick: bool) -> dict:
    """One design of ``arm`` over ``polytope``: the row of the module docstring."""
    load = os.getloadavg()[0]
    t0, c0 = time.perf_counter(), time.process_time()
    unc = run_uncertainty(arm, sampling=QUICK_SAMPLING if quick else DEFAULT_SAMPLING)
    if polytope == "pca":  # the 16-vertex PCA box that "auto" gave before the hybrid set
        pca = build_polytope(unc.samples, "pca", max_vertices=AUTO_PCA_VERTICES)
        unc = dataclasses.replace(
            unc,
            polytopes={**unc.polytopes, "pca": pca},
            coverage={**unc.coverage, "pca": coverage(pca, unc.fresh)},
        )
    run = run_design(arm, unc=unc, synthesis=SynthesisOptions(polytope=polytope, quick=quick))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    p, res, w = run.checks.polytope, run.result, run.checks.worst
    worst = max(run.check.worst_norm, w.norm)
    return {
        "arm": arm if isinstance(arm, str) else arm.name,
        "polytope": polytope,
        "set": run.polytope.description,
        "coverage": p.coverage,
        "coverage_ci": [p.coverage_low, p.coverage_high],
        "coverage_draws": p.n_samples,
        "gamma": res.gamma,
        "fresh_worst": run.check.worst_norm,
        "search_worst": w.norm,
        "ratio": res.gamma / worst,
        "guarantee": run.checks.guarantee,
        "design_s": wall,
        "design_cpu_s": cpu,
        "synthesis_s": res.solve_time,
        "load_before": load,
        "meets_bar": bool(p.coverage >= BAR_COVERAGE and res.gamma / worst <= BAR_RATIO),
    }


def line(r: dict) -> str:
    """One printed line of a row."""
    lo, hi = r["coverage_ci"]
    ci = "" if lo is None else f" (95 % CI {100 * lo:.3f}-{100 * hi:.3f} %)"
    return (
        f"{r['arm']:6s} {r['polytope']:6s} {r['guarantee']}: coverage "
        f"{100 * r['coverage']:.3f} % of "
        f"{r['coverage_draws']}{ci}; gamma {r['gamma']:.4g}, worst fresh {r['fresh_worst']:.4g}, "
        f"worst search {r['search_worst']:.4g}, ratio {r['ratio']:.3f}; design "
        f"{r['design_s']:.0f} s wall, {r['design_cpu_s']:.0f} s CPU "
        f"(synthesis {r['synthesis_s']:.1f} s); "
        f"{'meets' if r['meets_bar'] else 'misses'} the bar | {r['set']}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", default="ur5,panda,xarm7")
    parser.add_argument("--polytope", default="auto")
    parser.add_argument("--baseline", action="store_true", help="also the PCA box design")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--json", type=Path)
    parser.add_argument(
        "--corpus", default="", help="also quick designs of these tests/corpus entries (a,b,...)"
    )
    args = parser.parse_args(argv)
    rows = []
    jobs = [(arm, args.quick, False) for arm in args.arms.split(",") if arm]
    jobs += [(name, True, True) for name in args.corpus.split(",") if name]
    for arm, quick, in_corpus in jobs:
        kinds = [args.polytope] + (["pca"] if args.baseline and not in_corpus else [])
        for kind in kinds:
            try:
                rows.append(measure(corpus_robot(arm) if in_corpus else arm, kind, quick))
                print(line(rows[-1]), flush=True)
            except Exception as exc:  # a failed design is a result too
                rows.append({"arm": arm, "polytope": kind, "error": f"{type(exc).__name__}: {exc}"})
                print(f"{arm:6s} {kind:9s} failed: {rows[-1]['error']}", flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
