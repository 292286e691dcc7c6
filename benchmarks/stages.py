"""Where the time goes: a stage view of ``rbctrl demo`` and ``rbctrl design`` (issue 24 item 1).

Usage: python benchmarks/stages.py [--json FILE] [JOB ...]
       (jobs: demo_rr, demo_rr_quick, demo_panda_quick, design_xarm7; default: all)

Each job runs in a fresh interpreter (``--child``), as ``rbctrl`` would, with the pipeline's
stage functions wrapped in timers where the pipeline looks them up (:data:`HOOKS`). A stage's
time is *exclusive*: the LMI solves inside the cutting planes count as "LMI", not twice.
Wall and CPU time (this process, all threads; :func:`time.process_time`) are recorded per
stage; "other" is the rest of the command's wall time (imports, argument parsing, loading the
robot, printing). Work done in pool workers or forked children (the worst case and the λ
bound beside the fresh-plant check) is counted in the wall time of the stage that waits for it
("forked checks (wait)" for the latter; "plots (wait)" for the figures, drawn in forked
children), not in its CPU time. A hook whose target no longer
exists stops the run with its name, so that the table cannot silently lose a stage.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: (module where the pipeline looks the name up, attribute, stage).
HOOKS: tuple[tuple[str, str, str], ...] = (
    ("rbctrl.pipeline.uncertainty", "sample_error_models", "sampling"),
    ("rbctrl.pipeline.uncertainty", "build_polytope", "polytope"),
    ("rbctrl.pipeline.design", "build_polytope", "polytope"),
    ("rbctrl.pipeline.design", "calibrated_hybrid", "polytope"),
    ("rbctrl.pipeline.uncertainty", "calibrated_hybrid", "polytope"),
    ("rbctrl.pipeline.uncertainty", "coverage", "coverage"),
    ("rbctrl.pipeline.design", "coverage", "coverage"),
    ("rbctrl.certify.checks", "set_coverage", "coverage"),
    ("rbctrl.synthesis.cutting_plane", "synthesize", "LMI"),
    ("rbctrl.pipeline.design", "synthesize", "LMI"),
    ("rbctrl.pipeline.design", "synthesize_norm_bounded", "LMI"),
    ("rbctrl.pipeline.design", "synthesize_with_cuts", "cutting planes"),
    ("rbctrl.pipeline.design", "fresh_plant_check", "fresh plants"),
    ("rbctrl.certify.checks", "worst_case", "worst case"),
    ("rbctrl.certify.checks", "check_sampled_data", "sampled data"),
    ("rbctrl.pipeline.design", "lambda_bound", "lambda bound"),
    ("rbctrl.pipeline.design", "baseline_gains", "baselines"),
    ("rbctrl.cli.demo", "load_design", "design file"),
    ("rbctrl.pipeline.simulate", "run_one", "simulation"),
    ("rbctrl.report.plots", "plot_step", "plots"),
    ("rbctrl.report.plots", "plot_circle", "plots"),
    ("rbctrl.report.plots", "plot_disturbance_error", "plots"),
    ("rbctrl.report.plots", "plot_disturbance_torque", "plots"),
    ("rbctrl.report.plots", "plot_monte_carlo", "plots"),
    ("rbctrl.cli.demo", "run_animate", "animation"),
    ("rbctrl.pipeline.results_files", "PendingFigures.wait", "plots (wait)"),
    ("rbctrl.pipeline._beside", "Beside.result", "forked checks (wait)"),
    ("rbctrl.cli.demo", "write_report", "report"),
)

#: Job name -> ``rbctrl`` arguments (``OUT`` is replaced by a scratch folder).
JOBS: dict[str, list[str]] = {
    "demo_rr": ["demo", "--out", "OUT"],
    "demo_rr_quick": ["demo", "--quick", "--out", "OUT"],
    "demo_panda_quick": ["demo", "--robot", "panda", "--quick", "--out", "OUT"],
    "design_xarm7": ["design", "xarm7", "--out", "OUT/design.json"],
}


#: Stages that keep the time of the stages called inside them (waiting for the figures
#: goes through ``Beside.result``: it is plots' time, not the forked checks').
ABSORBING = frozenset({"plots (wait)"})


class _Clock:
    """Exclusive wall / CPU time per stage: a child stage's time leaves its parent's
    (except inside an :data:`ABSORBING` stage, which keeps it)."""

    def __init__(self) -> None:
        self.totals: dict[str, list[float]] = {}
        self.stack: list[list[float]] = []  # [child wall, child cpu] of each open stage
        self.open: list[str] = []  # the stages of self.stack

    def wrap(self, fn, stage: str):
        @functools.wraps(fn)
        def timed(*args, **kwargs):
            if self.open and self.open[-1] in ABSORBING:
                return fn(*args, **kwargs)
            self.stack.append([0.0, 0.0])
            self.open.append(stage)
            w0, c0 = time.perf_counter(), time.process_time()
            try:
                return fn(*args, **kwargs)
            finally:
                wall, cpu = time.perf_counter() - w0, time.process_time() - c0
                inner = self.stack.pop()
                self.open.pop()
                tot = self.totals.setdefault(stage, [0.0, 0.0, 0])
                tot[0] += wall - inner[0]
                tot[1] += cpu - inner[1]
                tot[2] += 1
                if self.stack:
                    self.stack[-1][0] += wall
                    self.stack[-1][1] += cpu

        return timed


def _child(args: list[str], out_json: Path) -> int:
    """Run ``rbctrl ARGS`` in this process with every hook installed; write the stages."""
    t0, c0 = time.perf_counter(), time.process_time()
    clock = _Clock()
    for module, attr, stage in HOOKS:
        owner = importlib.import_module(module)
        *path, name = attr.split(".")
        for part in path:  # a method: "Class.method"
            owner = getattr(owner, part, None)
        if owner is None or not hasattr(owner, name):
            raise SystemExit(f"stages: hook {module}.{attr} ({stage}) no longer exists")
        setattr(owner, name, clock.wrap(getattr(owner, name), stage))
    from rbctrl.cli.main import main

    status = main(args)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    stages = {k: {"wall_s": v[0], "cpu_s": v[1], "calls": v[2]} for k, v in clock.totals.items()}
    stages["other"] = {
        "wall_s": wall - sum(v[0] for v in clock.totals.values()),
        "cpu_s": cpu - sum(v[1] for v in clock.totals.values()),
        "calls": 1,
    }
    out_json.write_text(json.dumps({"status": status, "wall_s": wall, "stages": stages}))
    return 0 if status in (0, 3) else int(status or 1)


def run_job(name: str, args: list[str] | None = None) -> dict:
    """One job (``args``, default ``JOBS[name]``) in a fresh interpreter; its stages and
    totals."""
    args = JOBS[name] if args is None else args
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [a.replace("OUT", str(Path(tmp) / "out")) for a in args]
        (Path(tmp) / "out").mkdir()
        res = Path(tmp) / "stages.json"
        load0 = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
        proc = subprocess.run(
            [sys.executable, __file__, "--child", str(res), *cmd],
            capture_output=True,
            text=True,
            check=False,
            env=os.environ | {"PYTHONWARNINGS": "ignore"},
        )
        if proc.returncode != 0:
            raise RuntimeError(f"stages {name} exited {proc.returncode}: {proc.stderr[-1500:]}")
        data = json.loads(res.read_text())
    data["job"] = name
    data["command"] = "rbctrl " + " ".join(args).replace("OUT", "out")
    data["load"] = load0
    return data


def rows(data: dict) -> list[dict]:
    """Benchmark rows of one job: each stage's wall time, its CPU time as the baseline."""
    out = []
    for stage, v in sorted(data["stages"].items(), key=lambda kv: -kv[1]["wall_s"]):
        out.append(
            {
                "name": f"stage_{data['job']}_{stage.replace(' ', '_')}",
                "value": v["wall_s"],
                "unit": f"s wall of {data['wall_s']:.3g} s (baseline: CPU s; {v['calls']} calls)",
                "baseline": v["cpu_s"],
                "ratio": v["wall_s"] / data["wall_s"],
                "load_start": data["load"],
            }
        )
    return out


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--child"]:
        return _child(argv[2:], Path(argv[1]))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("jobs", nargs="*", help=f"jobs to run (default: all of {', '.join(JOBS)})")
    parser.add_argument("--json", type=Path, help="write the stage tables here")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.jobs) - set(JOBS))
    if unknown:
        parser.error(f"unknown jobs {unknown}; choose from {', '.join(JOBS)}")
    from bench_end_to_end import compile_bytecode

    compile_bytecode()  # as `pip install .` leaves it
    results = [run_job(j) for j in args.jobs or list(JOBS)]
    for data in results:
        print(f"\n{data['command']}: {data['wall_s']:.2f} s wall (load {data['load']})")
        for r in rows(data):
            stage = r["name"].removeprefix(f"stage_{data['job']}_")
            print(
                f"  {stage:<16}{r['value']:>8.2f} s wall {r['baseline']:>8.2f} s CPU"
                f"  {100 * r['ratio']:5.1f} %"
            )
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
