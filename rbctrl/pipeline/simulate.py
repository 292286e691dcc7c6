"""Run the paper's experiments for a design: ``rbctrl simulate`` (the replay is
:mod:`rbctrl.pipeline.animate`).

A results folder holds ``results.json`` (metrics per experiment and controller, the claims
as ratios), ``figures/*.png`` and ``trajectories.npz`` (the motion the animation replays).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass, field, fields
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rbctrl._version import __version__
from rbctrl.control.named import Controller
from rbctrl.core.checks import MAX_PLANTS, check_count
from rbctrl.errors import RbctrlError
from rbctrl.experiments.claims import claims
from rbctrl.experiments.metrics import Metrics
from rbctrl.experiments.montecarlo import PendingMonteCarlo
from rbctrl.experiments.options import DEFAULT_EXPERIMENT, ExperimentOptions
from rbctrl.experiments.scaling import start_pose
from rbctrl.experiments.summary import outcome
from rbctrl.files.design_file import LoadedDesign, load_design
from rbctrl.pipeline.early_runs import merge
from rbctrl.pipeline.experiments import EXPERIMENTS, check_experiment, run_one, start_montecarlo
from rbctrl.pipeline.results_files import PendingFigures, write_results

if TYPE_CHECKING:  # matplotlib and meshcat load when figures or animations are written
    from rbctrl.experiments.montecarlo import MonteCarloResult
    from rbctrl.experiments.pickup import PickupResult
    from rbctrl.experiments.scenarios import ExperimentResult
    from rbctrl.model.robot import Robot
    from rbctrl.pipeline.early_runs import EarlyRuns

__all__ = [
    "EXIT_CLAIM_FAILED",
    "EXPERIMENTS",
    "ENTRY_KEYS",
    "SimulationRun",
    "run_simulate",
]

#: Exit status of ``rbctrl simulate`` when it ran but rbctrl's K diverged or failed a claim.
EXIT_CLAIM_FAILED = 3

#: Controller colours in figures and animations (H∞ solid, baselines as ghosts).
COLORS = {"hinf": (0.15, 0.35, 0.8), "pd": (0.85, 0.3, 0.1), "paper": (0.2, 0.6, 0.2)}


@dataclass(frozen=True)
class SimulationRun:
    """Experiments of one design: their results and the JSON written for them.

    ``seconds``: wall time [s] of this process in the experiments (``"experiments"``: step,
    circle, disturbance and the pick-up), waiting for the Monte Carlo plants
    (``"monte_carlo_wait"``), starting and waiting for the figures (``"figures"``, drawn
    beside this process) and writing files (``"files"``). ``figures``: the figure writers
    still running when :func:`run_simulate` was asked not to wait (:meth:`wait_figures`).
    """

    design: LoadedDesign
    experiments: dict
    results: dict
    seconds: dict = field(default_factory=dict)
    figures: PendingFigures | None = field(default=None, compare=False, repr=False)

    def wait_figures(self) -> None:
        """Return once ``figures/*.png`` are written (at once if they already are)."""
        if self.figures is not None:
            self.figures.wait()


def run_simulate(
    design: str | os.PathLike[str] | LoadedDesign,
    *,
    experiment: str = "all",
    options: ExperimentOptions = DEFAULT_EXPERIMENT,
    out: str | os.PathLike[str] | None = None,
    verbose: bool = False,
    executor: Executor | None = None,
    early: EarlyRuns | None = None,
    wait_figures: bool = True,
) -> SimulationRun:
    """Run the requested experiments (Figs. 3–7) for every gain of a design.

    Args:
        design: design.json (or a loaded one).
        experiment: ``"step"``, ``"circle"``, ``"disturbance"``, ``"montecarlo"`` or ``"all"``.
        options: Horizons, sensor noise, Monte Carlo plants and the seed of every draw
            (:class:`~rbctrl.experiments.options.ExperimentOptions`).
        out: Folder for results.json, figures/ and trajectories.npz.
        verbose: Progress bars on stderr.
        executor: ``concurrent.futures.Executor`` for the Monte Carlo campaign.
        early: The runs of some gains started before (:func:`rbctrl.pipeline.early_runs.
            start_early`, the baselines while the design ran): used when they are the
            design's gains under these options (else cancelled and run here), merged with
            the runs of the other gains.
        wait_figures: Return once the figures are written (else they may still be drawn
            beside this process: :meth:`SimulationRun.wait_figures`).
    """
    loaded = design if isinstance(design, LoadedDesign) else load_design(design)
    wanted = check_experiment(experiment, allow_all=True)
    check_count(options.plants, "--plants", MAX_PLANTS, low=2)
    robot = loaded.robot
    controllers = [Controller(name, K) for name, K in loaded.gains.items()]
    if early is not None and not (early.covers(loaded.gains, options) and early.wanted == wanted):
        early.cancel()
        early = None
    if early is not None:  # only the gains not run early are run here
        controllers = [c for c in controllers if c.name not in early.gains]
    exps: dict = {}
    from rbctrl.core.progress import Progress

    clock = {"experiments": 0.0, "monte_carlo_wait": 0.0, "figures": 0.0, "files": 0.0}
    t = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal t
        now = time.perf_counter()
        clock[name] += now - t
        t = now

    pending = None
    figures = PendingFigures()
    if "montecarlo" in wanted and controllers:  # first: its plants run while the rest runs
        pending = _guarded(
            "monte_carlo",
            partial(start_montecarlo, robot, controllers, options, executor=executor),
        )
    try:
        bar = Progress("experiments", enabled=None if verbose else False, unit="exp")
        todo = [w for w in ("step", "circle", "disturbance") if w in wanted]
        for i, name in enumerate(todo):
            bar(i, len(todo), running=name)
            mine = None
            if controllers:
                mine = _guarded(name, partial(run_one, robot, name, controllers, options))
            if early is not None:
                theirs = _guarded(name, early.futures[name].result)
                mine = theirs if mine is None else merge(mine, theirs)
            exps[name] = mine
        if todo:
            bar(len(todo), len(todo))
        lap("experiments")
        if out is not None:  # drawn beside this process while it goes on
            figures.figures(Path(out), robot, exps)
        lap("figures")
        pickup, pickup_error = None, None
        payload = (loaded.data.get("uncertainty") or {}).get("payload")
        if payload and experiment == "all":
            try:
                bound = loaded.data.get("lambda_bound")
                pickup = _run_pickup(robot, loaded.gains, payload, options, bound)
            except RbctrlError as exc:  # no experiment's failure stops the report
                pickup_error = f"pickup: could not run ({exc.message})"
        lap("experiments")
    except BaseException:
        figures.cancel()
        if isinstance(pending, PendingMonteCarlo):
            pending.campaign.cancel()
        if early is not None:
            early.cancel()
        raise
    try:
        if isinstance(pending, PendingMonteCarlo):
            exps["monte_carlo"] = _guarded("monte_carlo", partial(pending.result, progress=verbose))
        elif pending is not None:
            exps["monte_carlo"] = pending  # it could not start: the reason
        if early is not None and "montecarlo" in wanted:
            theirs = early.monte_carlo
            if isinstance(theirs, PendingMonteCarlo):
                theirs = _guarded("monte_carlo", partial(theirs.result, progress=False))
            mine = exps.get("monte_carlo")
            exps["monte_carlo"] = theirs if mine is None else merge(mine, theirs)
        lap("monte_carlo_wait")
        results = _finish(loaded, exps, options, out, pickup, pickup_error, figures)
        lap("files")
        if wait_figures:
            figures.wait()
    except BaseException:
        figures.cancel()
        raise
    lap("figures")
    return SimulationRun(loaded, exps, results, clock, None if wait_figures else figures)


def _finish(
    loaded: LoadedDesign,
    exps: dict,
    options: ExperimentOptions,
    out: str | os.PathLike[str] | None,
    pickup: PickupResult | None,
    pickup_error: str | None,
    figures: PendingFigures,
) -> dict:
    """results.json's content; with ``out``, the Monte Carlo and pick-up figures started
    beside this process and the data files written."""
    results = _results(loaded, exps, options)
    if pickup is not None:
        results["pickup"] = pickup.to_dict()
    if pickup_error is not None:
        results["outcome"]["messages"].append(pickup_error)
    if out is not None:
        design_file = os.path.relpath(Path(loaded.path or "design.json"), Path(out))
        if "monte_carlo" in exps:
            figures.figures(Path(out), loaded.robot, {"monte_carlo": exps["monte_carlo"]})
        if pickup is not None:
            figures.start(partial(_pickup_png, pickup, Path(out) / "figures" / "pickup.png"))
        write_results(Path(out), exps, {**results, "design": design_file})
    return results


def _pickup_png(pickup: PickupResult, path: Path) -> None:
    from rbctrl.experiments.pickup import plot_pickup

    plot_pickup(pickup, path)


def _guarded(name: str, run: Callable[[], Any]) -> Any:
    """``run()``, or an experiment that did not run and says why (no experiment's failure
    stops the report)."""
    from rbctrl.experiments.scenarios import ExperimentResult

    try:
        return run()
    except RbctrlError as exc:
        return ExperimentResult(name, {}, {}, {}, not_run=f"{name}: could not run ({exc.message})")


def _run_pickup(
    robot: Robot,
    gains: dict[str, np.ndarray],
    payload: dict,
    options: ExperimentOptions,
    bound: dict | None = None,
) -> PickupResult:
    """The pick-up experiment of a design over a payload: the largest payload of the design's
    range, at its recorded COM and shape, grasped half-way along the circle while every
    controller keeps the identified (payload-free) model. With the design's ``lambda_bound``
    block, rbctrl's K is also held still at θ₀ with the payload and its steady error set
    against the bound (the ratio is recorded)."""
    from rbctrl.certify.lambda_bound import LambdaBound
    from rbctrl.experiments.pickup import run_pickup
    from rbctrl.uncertainty.payload import make_payload

    mass = float(payload["mass_range_kg"][1])
    shape = payload.get("shape", "point")
    size = payload.get("size_m") or []
    extra: dict[str, float | list[float]] = {}
    if shape == "sphere" and size:
        extra["radius"] = float(size[0])
    elif shape == "box" and size:
        extra["size"] = [float(x) for x in size]
    spec = make_payload(
        robot, mass, com=payload.get("com_m", (0, 0, 0)), shape=shape,
        frame=payload.get("frame"), **extra,
    )  # fmt: skip
    duration = options.pickup_duration
    lam = LambdaBound.from_dict(bound) if bound and "hinf" in gains else None
    if lam is not None:  # the bound is rbctrl's K's: its controller first
        gains = {"hinf": gains["hinf"], **gains}
    return run_pickup(
        robot,
        gains,
        mass,
        payload=spec,
        t_pick=duration / 2,
        duration=duration,
        q0=start_pose(robot, seed=options.seed),
        seed=options.seed,
        lambda_bound=lam,
    )


#: Keys of a controller's entry in results.json: the fields of
#: :class:`~rbctrl.experiments.metrics.Metrics`, named as in the API (None where the run
#: diverged; a Monte Carlo entry adds ``dispersion``).
ENTRY_KEYS = tuple(f.name for f in fields(Metrics) if f.name != "dispersion")


def _entries(exp: ExperimentResult | MonteCarloResult, order: list[str]) -> dict:
    """Controller → results.json entry of one experiment, in the order of ``order``:
    :meth:`Metrics.to_dict` for each controller that ran; diverged ones have the same keys
    (None) and ``diverged``, ``time_s``, ``reason``."""
    d = exp.to_dict()
    body = {c: {**m, "diverged": False} for c, m in d["metrics"].items()}
    for c, div in d["diverged"].items():
        body[c] = {**dict.fromkeys(ENTRY_KEYS), **div}
    body = {c: body[c] for c in sorted(body, key=lambda c: order.index(c) if c in order else 1e9)}
    body["settings"] = d["settings"]
    if d.get("not_run"):
        body["not_run"] = d["not_run"]
    return body


def _results(loaded: LoadedDesign, exps: dict, options: ExperimentOptions) -> dict:
    order = list(loaded.gains)
    body = {name: _entries(exp, order) for name, exp in exps.items()}
    divergences = [
        {"experiment": name, "controller": c, **div.to_dict()}
        for name, exp in exps.items()
        for c, div in exp.diverged.items()
    ]
    verdicts = claims(
        circle=exps.get("circle"),
        disturbance=exps.get("disturbance"),
        monte_carlo=exps.get("monte_carlo"),
        joint_names=list(loaded.robot.joint_names),
    )
    return {
        "rbctrl_version": __version__,
        "robot": loaded.data["robot"]["name"],
        "convention": loaded.data.get("convention"),
        "seed": options.seed,
        "quick": options.quick,
        "experiments": body,
        "claims": verdicts,
        "divergences": divergences,
        "outcome": outcome(
            divergences, verdicts, [e.not_run for e in exps.values() if getattr(e, "not_run", None)]
        ),
    }
