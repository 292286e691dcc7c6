"""Issue 19's λ "Done when": the certified steady joint-error bound against simulated holds.

Usage: python benchmarks/lambda_bound.py [--design FILE] [--masses 0.75,1.5,2.25,3]
[--random 6] [--duration 20] [--seed 0] [--json FILE]

The UR5 design over the bundled 0–3 kg payload spec
(:func:`rbctrl.uncertainty.payload.payload_spec_path`), made here by
:func:`rbctrl.pipeline.design.run_design` (or read from ``--design``, a design.json of
``rbctrl design ur5 --uncertainty <that spec>``, whose recorded ``lambda_bound`` block is the
bound). The arm holds still, picks the payload up at once and runs ``--duration`` s without
noise (:func:`rbctrl.experiments.pickup.run_hold_check`), for each payload mass and each pose:

* ``start``: the experiments' start pose θ₀ (:func:`rbctrl.experiments.scaling.start_pose`);
* ``random``: ``--random`` configurations drawn uniformly from the state box, held as θᵈ;
* ``worst``: the bound's per-joint worst configurations, aimed at (θᵈ such that the arm comes
  to rest there, :func:`rbctrl.experiments.pickup.rest_reference`).

Printed and written: the per-joint bound, the largest simulated steady error, the bound over
it (overall and without the ``worst`` poses), per-joint ratios, whether every simulated error
is within its joint's bound, and how far from rest the runs still were (drift). The bar:
bound ≥ every simulated steady error, and ≤ 3× the largest of them.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

from rbctrl.certify.lambda_bound import LambdaBound
from rbctrl.experiments.pickup import HOLD_DURATION, run_hold_check
from rbctrl.experiments.scaling import start_pose
from rbctrl.uncertainty.payload import payload_mass_range, payload_spec_path
from rbctrl.uncertainty.spec import load_spec

BAR_RATIO = 3.0
DEFAULT_MASSES = (0.75, 1.5, 2.25, 3.0)


def measure(
    design: str | None = None,
    masses=DEFAULT_MASSES,
    n_random: int = 6,
    duration: float = HOLD_DURATION,
    seed: int = 0,
) -> dict:
    """The holds of the module docstring against the design's steady λ bound."""
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    if design is None:
        from rbctrl.pipeline.design import run_design

        run = run_design("ur5", uncertainty=payload_spec_path("ur5"))
        robot, spec, K, bound = run.robot, run.uncertainty.spec, run.result.K, run.lambda_bound
    else:
        from rbctrl.files.design_file import load_design

        loaded = load_design(design)
        robot, K = loaded.robot, loaded.gains["hinf"]
        spec = load_spec(robot, payload_spec_path("ur5"))
        bound = LambdaBound.from_dict(loaded.data["lambda_bound"])
    design_s = time.perf_counter() - t0
    lo, hi = spec.q_range[:, 0], spec.q_range[:, 1]
    rng = np.random.default_rng([seed, 19])
    groups = {
        "start": (np.atleast_2d(start_pose(robot, seed=seed)), False),
        "random": (lo + rng.uniform(size=(int(n_random), robot.nv)) * (hi - lo), False),
        "worst": (np.asarray(bound.worst_q, float), True),
    }
    t1 = time.perf_counter()
    holds = {
        name: run_hold_check(
            robot, K, bound, masses, poses, payload=spec.payload, duration=duration, aim=aim
        )
        for name, (poses, aim) in groups.items()
    }
    sim_s = time.perf_counter() - t1
    steady = np.concatenate([h.steady.reshape(-1, robot.nv) for h in holds.values()])
    held = np.concatenate(
        [h.steady.reshape(-1, robot.nv) for k, h in holds.items() if k != "worst"]
    )
    b = np.asarray(bound.per_joint_steady, float)
    largest = float(steady.max())
    return {
        "arm": "ur5",
        "payload_kg": list(payload_mass_range(spec.payload, spec.parameters)),
        "masses_kg": [float(m) for m in masses],
        "duration_s": duration,
        "bound_rad": b.tolist(),
        "bound_max_rad": float(b.max()),
        "covers": bound.covers,
        "method": bound.method,
        "largest_error_rad": largest,
        "largest_per_joint_rad": steady.max(axis=0).tolist(),
        "ratio": float(b.max() / largest),
        "per_joint_ratio": (b / steady.max(axis=0)).tolist(),
        "ratio_without_worst_poses": float(b.max() / held.max()),
        "holds": bool(np.all(steady <= b)),
        "max_drift_rad": float(max(np.max(h.drift) for h in holds.values())),
        "runs": int(len(steady)),
        "groups": {k: h.to_dict() for k, h in holds.items()},
        "meets_bar": bool(np.all(steady <= b) and b.max() <= BAR_RATIO * largest),
        "design_s": design_s,
        "simulation_s": sim_s,
        "load_before": load,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--design", help="a design.json of the UR5 payload design")
    parser.add_argument("--masses", default=",".join(f"{m:g}" for m in DEFAULT_MASSES))
    parser.add_argument("--random", type=int, default=6, help="random poses of the box")
    parser.add_argument("--duration", type=float, default=HOLD_DURATION)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", help="write the measurement here")
    args = parser.parse_args(argv)
    masses = [float(m) for m in args.masses.split(",")]
    r = measure(args.design, masses, args.random, args.duration, args.seed)
    print(
        f"UR5 0-3 kg payload: steady lambda bound {r['bound_max_rad']:.4g} rad "
        f"(per joint {np.round(r['bound_rad'], 4).tolist()}), largest simulated steady error "
        f"{r['largest_error_rad']:.4g} rad over {r['runs']} holds, ratio {r['ratio']:.3f} "
        f"({r['ratio_without_worst_poses']:.3f} without the worst poses); every error within "
        f"its bound: {r['holds']}; max drift {r['max_drift_rad']:.2g} rad; "
        f"meets the bar: {r['meets_bar']}"
    )
    print(f"per-joint bound / largest error: {np.round(r['per_joint_ratio'], 3).tolist()}")
    print(f"covers: {r['covers']}")
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1))
    return 0 if r["meets_bar"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
