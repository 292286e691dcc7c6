"""Benchmarks measured side by side in one run; prints a table and writes JSON.

Usage: python benchmarks/run.py [--quick] [--json FILE] [--markdown FILE] [--no-demo]
       [--rows GROUP,...] [--tests]

Each row is {"name", "value", "unit", "baseline", "ratio"}: ``value`` and ``baseline`` are
measured in this same run, so the ratio does not depend on the machine's speed.
The ``commands`` and ``imports`` rows time fresh ``rbctrl`` processes as a user runs them
(``bench_end_to_end``); ``--tests`` adds the README's ``pytest`` (minutes, so only on request).
The load average is recorded at the start and the end, and with the rows that take long.
``--markdown`` writes the benchmarks page (``docs/benchmarks.md``) from the same run: the
machine it ran on (CPU model, cores, BLAS; no host name), the rows, and the headline numbers
of a demo run on the paper's arm taken from that run's ``results.json`` and ``design.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rbctrl.model.robot import Robot  # noqa: E402
from rbctrl.pipeline.uncertainty import load_robot_and_spec  # noqa: E402
from rbctrl.uncertainty._reference import sample_error_models_naive  # noqa: E402
from rbctrl.uncertainty.sampling import sample_error_models  # noqa: E402


def _best(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def mc_batched_vs_naive(name: str, quick: bool) -> dict:
    """Pairs per second, batched regressor evaluation against the naive loop."""
    robot, spec = load_robot_and_spec(name)
    n_fast, s_fast = (200, 50) if quick else (1000, 100)
    n_slow, s_slow = (10, 20) if quick else (30, 50)
    t_fast = _best(lambda: sample_error_models(robot, spec, n_fast, s_fast, seed=0), 3)
    t_slow = _best(lambda: sample_error_models_naive(robot, spec, n_slow, s_slow, seed=0), 1)
    fast = n_fast * s_fast / t_fast
    slow = n_slow * s_slow / t_slow
    return {
        "name": f"mc_batched_vs_naive_{'rr' if name == 'rr_planar' else name}",
        "value": fast,
        "unit": "pairs/s",
        "baseline": slow,
        "ratio": fast / slow,
    }


def mc_payload_batched_vs_naive(quick: bool) -> list[dict]:
    """UR5 with the bundled 0–3 kg payload spec: the batched body-parameter path against the
    naive loop, and the batched path with BLAS pinned to one thread against it unpinned
    (interleaved rounds, best of each)."""
    from rbctrl.core.threads import single_blas_thread
    from rbctrl.uncertainty.payload import payload_spec_path
    from rbctrl.uncertainty.spec import load_spec

    robot = Robot.from_name("ur5")
    spec = load_spec(robot, payload_spec_path("ur5"))
    n_fast, s_fast = (200, 50) if quick else (1000, 100)
    n_slow, s_slow = (10, 20) if quick else (30, 50)
    pinned = single_blas_thread(sample_error_models)
    t_fast = t_pin = float("inf")
    for _ in range(3):
        t_fast = min(
            t_fast, _best(lambda: sample_error_models(robot, spec, n_fast, s_fast, seed=0), 1)
        )
        t_pin = min(t_pin, _best(lambda: pinned(robot, spec, n_fast, s_fast, seed=0), 1))
    t_slow = _best(lambda: sample_error_models_naive(robot, spec, n_slow, s_slow, seed=0), 1)
    fast, pin, slow = (n * s / t for n, s, t in ((n_fast, s_fast, t_fast),
                                                 (n_fast, s_fast, t_pin),
                                                 (n_slow, s_slow, t_slow)))  # fmt: skip
    return [
        {
            "name": "mc_batched_vs_naive_ur5_payload",
            "value": fast,
            "unit": "pairs/s",
            "baseline": slow,
            "ratio": fast / slow,
        },
        {
            "name": "mc_batched_ur5_payload_pinned_vs_unpinned",
            "value": pin,
            "unit": "pairs/s (baseline: BLAS threads as started)",
            "baseline": fast,
            "ratio": pin / fast,
        },
    ]


def coverage_pairs_paired_vs_diagonal(quick: bool) -> dict:
    """xArm7: the independent (draw, state) pairs of a set's coverage computed pair by pair
    (:func:`rbctrl.uncertainty.paired.paired_error_models`, batches of
    :data:`rbctrl.certify.checks.COVERAGE_BATCH`) against the diagonal of the full sampler's
    m × m batches (``independent_models``, m = 100, what a design ran before); pairs per
    second, with the load average before and after."""
    from rbctrl.certify.checks import COVERAGE_BATCH
    from rbctrl.certify.samples import independent_models
    from rbctrl.uncertainty.paired import paired_error_models

    robot, spec = load_robot_and_spec("xarm7")
    n_fast, n_slow = (10_000, 500) if quick else (COVERAGE_BATCH * 2, 2_000)
    load0 = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    t_fast = _best(lambda: paired_error_models(robot, spec, n_fast, 1, batch=COVERAGE_BATCH), 2)
    t_slow = _best(lambda: independent_models(sample_error_models, robot, spec, n_slow, 1), 1)
    load1 = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    return {
        "name": "coverage_pairs_xarm7_paired_vs_diagonal",
        "value": n_fast / t_fast,
        "unit": "pairs/s (baseline: the diagonal of m x m batches)",
        "baseline": n_slow / t_slow,
        "ratio": (n_fast / t_fast) / (n_slow / t_slow),
        "load_before_after": [load0, load1],
    }


def design_end_to_end_rows(quick: bool) -> list[dict]:
    """``run_design`` end to end (sampling, cutting planes, fresh plants, worst case,
    sampled-data check) on UR5 and the 7-joint xArm7: wall time against CPU time.

    The ratio wall/CPU shows how much of the wall time the machine's load added (the
    design is single-threaded: on an idle machine the ratio is about 1).
    """
    from rbctrl.pipeline.design import run_design
    from rbctrl.synthesis.options import SynthesisOptions
    from rbctrl.uncertainty.options import QUICK_SAMPLING, SamplingOptions

    sampling = QUICK_SAMPLING if quick else SamplingOptions()
    rows = []
    for name in ("ur5", "xarm7"):
        t0, c0 = time.perf_counter(), time.process_time()
        run_design(name, sampling=sampling, synthesis=SynthesisOptions(quick=quick))
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        rows.append(
            {
                "name": f"design_end_to_end_{name}{'_quick' if quick else ''}",
                "value": wall,
                "unit": "s wall (baseline: CPU s)",
                "baseline": cpu,
                "ratio": wall / cpu,
            }
        )
    return rows


def optional_rows(quick: bool, sim: bool = True, lmi: bool = True) -> list[dict]:
    """Rows of later layers (synthesis, simulation), when those are installed."""
    rows = []
    try:
        from bench_lmi import benchmark_rows as lmi_rows
    except ImportError:
        lmi_rows = None
    if lmi_rows is not None and lmi:
        rows += lmi_rows(quick=quick)
    try:
        from bench_simulation import benchmark_simulation, benchmark_step
    except ImportError:
        benchmark_simulation = benchmark_step = None
    if benchmark_simulation is not None and sim:
        duration, repeats = (2.0, 2) if quick else (10.0, 3)
        for key, bench in (("sim_rr", benchmark_simulation), ("sim_rr_step", benchmark_step)):
            load0 = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
            res = bench(duration=duration, repeats=repeats)
            load1 = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
            rows.append(
                {
                    "name": f"{key}_vs_pinocchio_floor",
                    "value": res[f"{key}_wall_s"],
                    "unit": f"s wall for {duration:g} s at 1 kHz (baseline: its Pinocchio calls)",
                    "baseline": res["pinocchio_floor_s"],
                    "ratio": res["pinocchio_floor_ratio"],
                    "ratio_cpu": res["pinocchio_floor_ratio_cpu"],
                    "realtime_factor": res[f"{key}_realtime_factor"],
                    "calls": res["calls"],
                    "load_before_after": [load0, load1],
                }
            )
    return rows


_LMI_PROBE = """
import json, sys
sys.path.insert(0, sys.argv[2])
from bench_lmi import synthetic_vertices
from rbctrl.synthesis.lmi import synthesize
vs = synthetic_vertices(7, 16, 0)
best = min(synthesize(vs).solve_time for _ in range(int(sys.argv[1])))
print(json.dumps(best))
"""


def lmi_blas_threads(quick: bool) -> list[dict]:
    """n = 7, 16 vertices: the default solve (the solver pins BLAS to one thread itself)
    against the same solve in a process started with ``OPENBLAS_NUM_THREADS=1``, and
    against the same solve with the pin lifted (BLAS threads as the process starts them)."""
    from bench_lmi import synthetic_vertices

    from rbctrl.synthesis.lmi import synthesize

    vs = synthetic_vertices(7, 16, 0)
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    pinned = unpinned = env_one = float("inf")
    for _ in range(2 if quick else 3):  # interleaved, so a change of load hits all three
        pinned = min(pinned, synthesize(vs).solve_time)
        unpinned = min(unpinned, synthesize.__wrapped__(vs).solve_time)
        out = subprocess.run(
            [sys.executable, "-c", _LMI_PROBE, "1", str(Path(__file__).resolve().parent)],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        env_one = min(env_one, float(json.loads(out.strip().splitlines()[-1])))
    return [
        {
            "name": "lmi_n7_pinned_vs_env_1_thread",
            "value": pinned,
            "unit": "s",
            "baseline": env_one,
            "ratio": pinned / env_one,
        },
        {
            "name": "lmi_n7_unpinned_vs_pinned",
            "value": unpinned,
            "unit": "s",
            "baseline": pinned,
            "ratio": unpinned / pinned,
        },
    ]


def demo_numbers(quick: bool) -> dict:
    """Run ``rbctrl demo`` on the paper's arm into a temporary folder; headline numbers."""
    from rbctrl.cli.demo import run_demo

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_demo(quick=quick, out=Path(tmp) / "out")
        wall = time.perf_counter() - t0
        results = json.loads((Path(tmp) / "out" / "results.json").read_text())
        design = json.loads((Path(tmp) / "out" / "design.json").read_text())
    return {"quick": quick, "wall_s": wall, "results": results, "design": design}


def departures() -> dict:
    """The measurements behind the README's "departs from the paper": how much of 10,000
    fresh RR samples the paper's two-vertex polytope and the default box contain, and
    Eq. (35) solved literally (``mode="paper"``) on the paper's polytope."""
    import warnings

    import numpy as np

    from rbctrl.pipeline.uncertainty import run_uncertainty
    from rbctrl.polytope.build import build_polytope
    from rbctrl.synthesis.lmi import synthesize
    from rbctrl.uncertainty.options import SamplingOptions

    unc = run_uncertainty("rr_planar", sampling=SamplingOptions(1000, 100, seed=0))
    paper = build_polytope(unc.samples, "paper")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lit = synthesize(paper.vertices, mode="paper")
    return {
        "fresh_samples": len(unc.fresh.eta),
        "coverage": dict(unc.coverage),
        "n_vertices": dict(unc.n_vertices),
        "paper_mode_gamma": lit.gamma,
        "paper_mode_max_abs_K": float(np.abs(lit.K).max()),
    }


def machine() -> dict:
    """What the numbers were measured on: CPU model, cores, Python, NumPy and BLAS."""
    import platform

    import numpy as np
    from threadpoolctl import threadpool_info

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    blas = sorted(
        {f"{i['internal_api']} {i.get('version') or ''}".strip() for i in threadpool_info()}
    )
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "blas": ", ".join(blas),
        "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None,
    }


def _g(x: float | None) -> str:
    """Three significant digits; "—" for a value the run did not produce (e.g. PD's metric
    in a claim not judged because PD left its range)."""
    if x is None or (isinstance(x, float) and x != x):
        return "—"
    return f"{x:.3g}"


def stage_table(stage_data: list[dict]) -> list[str]:
    """Markdown lines: one column per job, one row per stage (exclusive wall [s])."""
    names: list[str] = []
    for d in stage_data:
        for k in sorted(d["stages"], key=lambda k: -d["stages"][k]["wall_s"]):
            if k not in names:
                names.append(k)
    head = " | ".join(f"`{d['command']}`" for d in stage_data)
    lines = [
        "",
        "## Where the time goes",
        "",
        "Generated by `benchmarks/stages.py` in the same run: each command in a fresh "
        "process, its pipeline stages timed where the pipeline calls them (exclusive wall "
        "time [s]; CPU time in the JSON). Pool workers' time counts in the stage that waits.",
        "",
        f"| stage | {head} |",
        "| --- |" + " ---: |" * len(stage_data),
    ]
    for k in names:
        cells = " | ".join(
            f"{d['stages'][k]['wall_s']:.2f}" if k in d["stages"] else "—" for d in stage_data
        )
        lines.append(f"| {k} | {cells} |")
    total = " | ".join(f"**{d['wall_s']:.2f}**" for d in stage_data)
    load = " | ".join(_g(d["load"]) for d in stage_data)
    lines += [f"| total | {total} |", f"| load at start | {load} |"]
    return lines


def markdown(
    rows: list[dict],
    mach: dict,
    demo: dict | None,
    dep: dict | None,
    stage_data: list[dict] | None = None,
) -> str:
    """The benchmarks page: machine, rows, stages, and the demo's headline numbers."""
    load = mach["load_average"]
    lines = [
        "# Benchmarks",
        "",
        "Generated by `python benchmarks/run.py --markdown docs/benchmarks.md`; do not edit.",
        "Every ratio compares two measurements taken side by side in the same run.",
        "",
        f"Machine: {mach['cpu']}, {mach['cores']} cores, Python {mach['python']}, "
        f"NumPy {mach['numpy']} ({mach['blas']})"
        + (
            f", load average {mach['load_average_start'][0]:.2f} at the start"
            if mach.get("load_average_start")
            else ""
        )
        + (f", {load[0]:.2f} at the end" if load else "")
        + ". rbctrl's bytecode is compiled before the rows, as `pip install .` leaves it"
        + (
            f" ({mach['bytecode_compiled']} modules compiled for this run)"
            if mach.get("bytecode_compiled")
            else ""
        )
        + ".",
        "",
        "| row | value | unit | baseline | ratio | load | peak RSS [MB] |",
        "| --- | ---: | --- | ---: | ---: | --- | ---: |",
    ]
    lines += [
        f"| {r['name']} | {_g(r['value'])} | {r['unit']} | {_g(r['baseline'])} | {_g(r['ratio'])} "
        f"| {_load_cell(r)} | {_g(r['max_rss_mb']) if 'max_rss_mb' in r else ''} |"
        for r in rows
    ]
    if stage_data:
        lines += stage_table(stage_data)
    if demo is not None:
        res, des = demo["results"], demo["design"]
        lines += [
            "",
            "## `rbctrl demo` on the paper's arm" + (" (quick)" if demo["quick"] else ""),
            "",
            f"Seed {res['seed']}, wall time {demo['wall_s']:.1f} s on the machine above.",
            "",
            "PD and H∞: the largest value over the joints; the ratio is the worst joint's "
            "(claims are judged per joint).",
            "",
            "| claim | metric | PD | rbctrl H∞ | worst-joint PD / H∞ | verdict |",
            "| --- | --- | ---: | ---: | ---: | --- |",
        ]
        for name, c in res["claims"].items():
            verdict = c.get("verdict", "holds" if c["holds"] else "fails")
            if c.get("worse_joints"):
                verdict += " (" + ", ".join(map(str, c["worse_joints"])) + ")"
            lines.append(
                f"| {name} | {c['metric']} | {_g(c['pd'])} | {_g(c['hinf'])} | "
                f"{_g(c['ratio'])} | {verdict} |"
            )
        lines += ["", "Design (`design.json`):", ""]
        for key, value in _design_lines(des):
            lines.append(f"- {key}: {value}")
    if dep is not None:
        lines += [
            "",
            "## Departures from the paper, measured",
            "",
            f"Coverage of {dep['fresh_samples']} fresh RR samples (seed 0):",
            "",
            "| polytope | vertices | coverage |",
            "| --- | ---: | ---: |",
        ]
        for m, c in dep["coverage"].items():
            lines.append(f"| {m} | {dep['n_vertices'][m]} | {100 * c:.1f} % |")
        lines += [
            "",
            "Eq. (35) solved literally (C = I, D = 0, no region) on the paper's polytope: "
            f"γ = {_g(dep['paper_mode_gamma'])} with max|K| = {_g(dep['paper_mode_max_abs_K'])}.",
        ]
    return "\n".join(lines) + "\n"


def _load_cell(row: dict) -> str:
    """The load average before–after a row, when the row recorded it."""
    load = [x for x in row.get("load_before_after", ()) if x is not None]
    return "–".join(f"{x:.1f}" for x in load)


def _design_lines(des: dict) -> list[tuple[str, str]]:
    ctrl, poly, ver = des["controller"], des["polytope"], des["verification"]
    norms = ver["vertex_hinf_norms"]
    return [
        ("γ (LMI bound)", _g(ctrl["gamma"])),
        ("solver", f"{ctrl['solver']} ({ctrl['status']}), solve {ctrl['solve_time']:.2f} s"),
        ("max\\|K\\|", _g(max(abs(x) for row in ctrl["K"] for x in row))),
        ("polytope", f"{poly['description']}; {poly['n_polytope_vertices']} vertices"),
        ("coverage of fresh samples", f"{100 * poly['coverage']:.1f} %"),
        ("worst vertex H∞ norm", _g(max(norms))),
        (
            f"fresh plants ({ver['fresh_samples']})",
            f"{100 * ver['fresh_stable_fraction']:.1f} % stable, "
            f"{100 * ver['fresh_within_gamma_fraction']:.1f} % within γ, "
            f"worst norm {_g(ver['fresh_worst_norm'])}",
        ),
    ] + [(f"baseline {k}: worst vertex norm", _g(b["gamma"])) for k, b in des["baselines"].items()]


def cli_startup_rows(repeat: int = 7) -> list[dict]:
    """``rbctrl --help`` and a usage error against ``python -c "import pinocchio"``: each
    command in a fresh interpreter, interleaved, best of ``repeat`` (issue 22: ≤ 1.2×)."""
    py = sys.executable
    cmds = {
        "pinocchio": [py, "-c", "import pinocchio"],
        "help": [py, "-m", "rbctrl.cli.main", "--help"],
        "usage_error": [py, "-m", "rbctrl.cli.main", "design", "rr_planar"],
    }
    best = dict.fromkeys(cmds, float("inf"))
    for _ in range(repeat):
        for key, cmd in cmds.items():
            t0 = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=False)
            best[key] = min(best[key], time.perf_counter() - t0)
    return [
        {
            "name": f"cli_{key}_vs_import_pinocchio",
            "value": best[key],
            "unit": "s",
            "baseline": best["pinocchio"],
            "ratio": best[key] / best["pinocchio"],
        }
        for key in ("help", "usage_error")
    ]


#: Row groups; "certset" and "lambda" (issue 19's bars: full designs of three arms, and
#: simulated holds) take minutes and run only when named.
GROUPS = (
    "cli", "sampling", "sim", "lmi", "campaign", "design", "imports", "commands", "stages",
    "certset", "lambda",
)  # fmt: skip
DEFAULT_GROUPS = GROUPS[:-2]


def certset_rows(quick: bool) -> list[dict]:
    """Issue 19's first bar per arm (``benchmarks/certset.py``): the default set's γ against
    the worst plant found (fresh plants and the worst-case search), its measured coverage in
    the unit, and the design's wall time against the 16-vertex PCA box's, side by side."""
    from certset import measure as certset_measure

    rows = []
    for arm in ("ur5",) if quick else ("ur5", "panda", "xarm7"):
        new = certset_measure(arm, "auto", quick)
        old = certset_measure(arm, "pca", quick)
        worst = max(new["fresh_worst"], new["search_worst"])
        lo, hi = new["coverage_ci"]
        rows.append(
            {
                "name": f"certset_{arm}_gamma_vs_worst_plant",
                "value": new["gamma"],
                "unit": f"γ ({new['guarantee']} certificate; the set holds "
                f"{100 * new['coverage']:.3f} % of {new['coverage_draws']} independent draws, "
                f"95 % CI {100 * lo:.3f}–{100 * hi:.3f} %) (baseline: worst plant found)",
                "baseline": worst,
                "ratio": new["gamma"] / worst,
                "meets_bar": new["meets_bar"],
            }
        )
        rows.append(
            {
                "name": f"certset_{arm}_design_auto_vs_pca_box",
                "value": new["design_s"],
                "unit": "s wall, in-process design (baseline: the 16-vertex PCA box with cuts)",
                "baseline": old["design_s"],
                "ratio": new["design_s"] / old["design_s"],
            }
        )
    return rows


def lambda_rows(quick: bool) -> list[dict]:
    """Issue 19's λ bar (``benchmarks/lambda_bound.py``): the UR5 0–3 kg payload design's
    steady λ bound against the largest steady error of its simulated holds."""
    from lambda_bound import measure as lambda_measure

    r = lambda_measure(masses=(1.5, 3.0) if quick else (0.75, 1.5, 2.25, 3.0))
    return [
        {
            "name": "lambda_ur5_payload_bound_vs_largest_hold",
            "value": r["bound_max_rad"],
            "unit": f"rad, steady lambda bound (baseline: largest steady error of {r['runs']} "
            f"simulated holds; every error within its joint's bound: {r['holds']})",
            "baseline": r["largest_error_rad"],
            "ratio": r["ratio"],
            "meets_bar": r["meets_bar"],
        }
    ]


def measure(groups: tuple[str, ...], quick: bool) -> list[dict]:
    """The rows of the selected ``groups`` (see :data:`GROUPS`), in this order."""
    from bench_end_to_end import import_rows, user_rows

    rows: list[dict] = []
    if "cli" in groups:
        rows += cli_startup_rows(3 if quick else 7)
    if "sampling" in groups:
        rows += [mc_batched_vs_naive("rr_planar", quick), mc_batched_vs_naive("ur5", quick)]
        rows += mc_payload_batched_vs_naive(quick)
        rows.append(coverage_pairs_paired_vs_diagonal(quick))
    if "sim" in groups or "lmi" in groups:
        rows += optional_rows(quick, sim="sim" in groups, lmi="lmi" in groups)
    if "lmi" in groups:
        rows += lmi_blas_threads(quick)
    if "campaign" in groups:
        from bench_campaign import campaign_scaling

        rows.append(campaign_scaling(quick))
    if "design" in groups:
        rows += design_end_to_end_rows(quick)
    if "imports" in groups:
        rows += import_rows(quick)
    if "commands" in groups:
        rows += user_rows(quick)
    if "certset" in groups:
        rows += certset_rows(quick)
    if "lambda" in groups:
        rows += lambda_rows(quick)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller problems")
    parser.add_argument("--json", type=Path, help="write the results here")
    parser.add_argument("--markdown", type=Path, help="write the benchmarks page here")
    parser.add_argument("--no-demo", action="store_true", help="skip the demo run")
    parser.add_argument(
        "--rows",
        default=",".join(DEFAULT_GROUPS),
        help=f"comma-separated groups of rows of {','.join(GROUPS)} (default: all but the "
        "last two)",
    )
    parser.add_argument(
        "--tests", action="store_true", help="also time the README's pytest (minutes)"
    )
    args = parser.parse_args(argv)
    groups = tuple(g.strip() for g in args.rows.split(",") if g.strip())
    unknown = sorted(set(groups) - set(GROUPS))
    if unknown:
        parser.error(f"unknown row groups {unknown}; choose from {', '.join(GROUPS)}")
    load_start = os.getloadavg() if hasattr(os, "getloadavg") else None
    from bench_end_to_end import compile_bytecode

    compiled = compile_bytecode()  # as `pip install .` leaves it: fresh processes load .pyc
    Robot.from_name("rr_planar")  # warm-up imports
    rows = measure(groups, args.quick)
    if args.tests:
        from bench_end_to_end import pytest_row

        rows += pytest_row(Path(__file__).resolve().parents[1])
    print(f"{'name':<44}{'value':>12}{'baseline':>12}{'ratio':>9}  unit")
    for r in rows:
        print(
            f"{r['name']:<44}{r['value']:>12.4g}{r['baseline']:>12.4g}{r['ratio']:>9.3g}"
            f"  {r['unit']}"
        )
    stage_data = None
    if "stages" in groups:
        from stages import JOBS, run_job

        stage_data = [run_job(j) for j in JOBS]
    mach = machine() | {"load_average_start": load_start, "bytecode_compiled": compiled}
    demo = None if args.no_demo else demo_numbers(args.quick)
    dep = None if args.no_demo else departures()
    if args.json:
        payload = {"machine": mach, "results": rows}
        if demo is not None:
            payload["demo"] = {k: demo[k] for k in ("quick", "wall_s")} | {
                "claims": demo["results"]["claims"]
            }
        if dep is not None:
            payload["departures"] = dep
        if stage_data is not None:
            payload["stages"] = stage_data
        args.json.write_text(json.dumps(payload, indent=2) + "\n")
    if args.markdown:
        args.markdown.parent.mkdir(parents=True, exist_ok=True)
        args.markdown.write_text(markdown(rows, mach, demo, dep, stage_data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
