"""Experiments of gains known before the design, run in worker processes meanwhile.

The baselines a design is compared with (:func:`rbctrl.control.baselines.baseline_gains`:
the PD gain of the arm's joints, and the paper's K on the paper's arm) do not depend on the
design. :func:`start_early` submits their step, circle, disturbance and Monte Carlo runs to
an executor while the design runs in the calling process; :func:`rbctrl.pipeline.simulate.
run_simulate` then runs only rbctrl's K and :func:`merge` puts the two halves together.

Each controller's run is independent of the others (same plant, same reference, the same
seed for every controller's noise, :func:`rbctrl.experiments.scenarios.run_step` and
:mod:`rbctrl.experiments.montecarlo`), so the merged result equals the one run of all
controllers: the runs, metrics and divergences of the controllers, in the design's order.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, Future
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from rbctrl.control.named import Controller
from rbctrl.errors import RbctrlError
from rbctrl.experiments.campaign import PlantSpec
from rbctrl.experiments.options import ExperimentOptions
from rbctrl.experiments.scenarios import ExperimentResult
from rbctrl.pipeline.experiments import EXPERIMENTS, run_one, start_montecarlo

if TYPE_CHECKING:
    from rbctrl.experiments.montecarlo import MonteCarloResult
    from rbctrl.model.robot import Robot

__all__ = ["EarlyRuns", "merge", "start_early"]


def run_job(job: tuple) -> ExperimentResult | MonteCarloResult:
    """One experiment of the early controllers in a worker (module-level, picklable): the
    robot rebuilt from its spec; an experiment that cannot run is a result saying why."""
    spec, name, pairs, options = job
    controllers = [Controller(n, np.asarray(K, dtype=float)) for n, K in pairs]
    try:
        return run_one(spec.build(), name, controllers, options)
    except RbctrlError as exc:
        return ExperimentResult(name, {}, {}, {}, not_run=f"{name}: could not run ({exc.message})")


@dataclass(frozen=True)
class EarlyRuns:
    """Experiments submitted by :func:`start_early`: the gains they run (name → K), the
    options, the futures of step / circle / disturbance and the pending Monte Carlo (or the
    result that says why it could not start)."""

    gains: Mapping[str, np.ndarray]
    options: ExperimentOptions
    wanted: tuple[str, ...]
    futures: Mapping[str, Future]
    monte_carlo: object

    def covers(self, gains: Mapping[str, np.ndarray], options: ExperimentOptions) -> bool:
        """Whether these runs are those of ``gains`` (same names, equal K) under ``options``."""
        return options == self.options and all(
            name in gains and np.array_equal(gains[name], K) for name, K in self.gains.items()
        )

    def cancel(self) -> None:
        """Cancel what has not started."""
        for fut in self.futures.values():
            fut.cancel()
        campaign = getattr(self.monte_carlo, "campaign", None)
        if campaign is not None:
            campaign.cancel()


def start_early(
    robot: Robot,
    gains: Mapping[str, np.ndarray],
    options: ExperimentOptions,
    executor: Executor,
    wanted: Sequence[str] = EXPERIMENTS,
) -> EarlyRuns:
    """Submit the ``wanted`` experiments of ``gains`` on ``robot`` to ``executor`` and return."""
    controllers = [Controller(n, np.asarray(K, dtype=float)) for n, K in gains.items()]
    pairs = [(c.name, np.asarray(c.K).tolist()) for c in controllers]
    spec = PlantSpec.of(robot)
    futures = {
        name: executor.submit(run_job, (spec, name, pairs, options))
        for name in ("step", "circle", "disturbance")
        if name in wanted
    }
    mc: object = None
    if "montecarlo" in wanted:
        try:
            mc = start_montecarlo(robot, controllers, options, executor=executor)
        except RbctrlError as exc:
            why = f"monte_carlo: could not run ({exc.message})"
            mc = ExperimentResult("monte_carlo", {}, {}, {}, not_run=why)
    gains_run = {c.name: np.asarray(c.K) for c in controllers}
    return EarlyRuns(gains_run, options, tuple(wanted), futures, mc)


def merge(first: Any, second: Any) -> Any:
    """One experiment's result of two disjoint sets of controllers, ``first``'s first
    (runs or Monte Carlo responses, metrics, divergences); an experiment that could not run
    in either half could not run."""
    for part in (first, second):
        if getattr(part, "not_run", None):
            return part
    if hasattr(first, "q") and isinstance(first.q, Mapping):  # a Monte Carlo result
        return replace(
            first,
            q={**first.q, **second.q},
            metrics={**first.metrics, **second.metrics},
            diverged={**first.diverged, **second.diverged},
        )
    return replace(
        first,
        runs={**first.runs, **second.runs},
        metrics={**first.metrics, **second.metrics},
        diverged={**first.diverged, **second.diverged},
    )
