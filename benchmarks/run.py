"""Benchmarks measured side by side in one run; prints a table and writes JSON.

Usage: python benchmarks/run.py [--quick] [--json FILE]

Each row is {"name", "value", "unit", "baseline", "ratio"}: ``value`` and ``baseline`` are
measured in this same run, so the ratio does not depend on the machine's speed.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rbctrl.model import Robot  # noqa: E402
from rbctrl.pipeline import load_robot_and_spec  # noqa: E402
from rbctrl.sampling import sample_error_models, sample_error_models_naive  # noqa: E402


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


def mc_payload_batched_vs_naive(quick: bool) -> dict:
    """UR5 with the bundled 0–3 kg payload spec: batched body-parameter path vs naive loop."""
    from rbctrl.payload import payload_spec_path
    from rbctrl.uncertainty import load_spec

    robot = Robot.from_name("ur5")
    spec = load_spec(robot, payload_spec_path("ur5"))
    n_fast, s_fast = (200, 50) if quick else (1000, 100)
    n_slow, s_slow = (10, 20) if quick else (30, 50)
    t_fast = _best(lambda: sample_error_models(robot, spec, n_fast, s_fast, seed=0), 3)
    t_slow = _best(lambda: sample_error_models_naive(robot, spec, n_slow, s_slow, seed=0), 1)
    fast = n_fast * s_fast / t_fast
    slow = n_slow * s_slow / t_slow
    return {
        "name": "mc_batched_vs_naive_ur5_payload",
        "value": fast,
        "unit": "pairs/s",
        "baseline": slow,
        "ratio": fast / slow,
    }


def campaign_scaling(quick: bool) -> dict:
    """Monte Carlo plants per second on 2 worker processes against 1, same plants."""
    from concurrent.futures import ProcessPoolExecutor

    from rbctrl.baselines import PAPER_K, pd_gain
    from rbctrl.experiments import run_monte_carlo

    robot = Robot.from_name("rr_planar")
    gains = {"hinf": PAPER_K, "pd": pd_gain(2)}
    plants, duration = (4, 1.0) if quick else (8, 3.0)
    rate = {}
    for workers in (1, 2):
        with ProcessPoolExecutor(max_workers=workers) as pool:
            pool.submit(int, 0).result()  # start the workers before timing
            t0 = time.perf_counter()
            run_monte_carlo(
                robot, gains, n_plants=plants, duration=duration, executor=pool, chunksize=1
            )
            rate[workers] = plants / (time.perf_counter() - t0)
    return {
        "name": "campaign_plants_per_s_2_vs_1_workers",
        "value": rate[2],
        "unit": "plants/s",
        "baseline": rate[1],
        "ratio": rate[2] / rate[1],
    }


def optional_rows(quick: bool) -> list[dict]:
    """Rows of later layers (synthesis, simulation), when those are installed."""
    rows = []
    try:
        from rbctrl.synthesis import benchmark_rows as lmi_rows
    except ImportError:
        lmi_rows = None
    if lmi_rows is not None:
        rows += lmi_rows(quick=quick)
    try:
        from rbctrl.simulation import benchmark_simulation
    except ImportError:
        benchmark_simulation = None
    if benchmark_simulation is not None:
        res = benchmark_simulation()
        rows.append(
            {
                "name": "sim_rr_realtime_factor",
                "value": res["sim_rr_realtime_factor"],
                "unit": "simulated s / wall s",
                "baseline": 1.0,
                "ratio": res["sim_rr_realtime_factor"],
                "pinocchio_floor_ratio": res.get("pinocchio_floor_ratio"),
            }
        )
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller problems")
    parser.add_argument("--json", type=Path, help="write the results here")
    args = parser.parse_args(argv)
    Robot.from_name("rr_planar")  # warm-up imports
    rows = [mc_batched_vs_naive("rr_planar", args.quick), mc_batched_vs_naive("ur5", args.quick)]
    rows.append(mc_payload_batched_vs_naive(args.quick))
    rows += optional_rows(args.quick)
    rows.append(campaign_scaling(args.quick))
    print(f"{'name':<32}{'value':>14}{'unit':>22}{'baseline':>14}{'ratio':>10}")
    for r in rows:
        print(
            f"{r['name']:<32}{r['value']:>14.4g}{r['unit']:>22}"
            f"{r['baseline']:>14.4g}{r['ratio']:>10.3g}"
        )
    if args.json:
        args.json.write_text(json.dumps({"results": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
