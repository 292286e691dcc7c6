"""The one dispatcher of the paper's experiments: a name, a list of controllers, options.

:func:`run_one` runs ``"step"`` (Fig. 3), ``"circle"`` (Fig. 4), ``"disturbance"``
(Figs. 5–6) or ``"montecarlo"`` (Fig. 7) of :mod:`rbctrl.experiments.scenarios` for a list
of :class:`~rbctrl.control.named.Controller` values, with the horizons, the noise and the
seed of one :class:`~rbctrl.experiments.options.ExperimentOptions`;
:meth:`rbctrl.Design.simulate`, :func:`rbctrl.run_experiment` and ``rbctrl simulate`` all
call it. The seed reaches every draw: the sensor noise, the Monte Carlo plants and the
start pose θ₀ of an arm other than the paper's (:func:`start_pose`).
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import Executor

import numpy as np

from rbctrl.control.named import Controller, gains
from rbctrl.errors import SimulationError
from rbctrl.experiments.montecarlo import MonteCarloResult, PendingMonteCarlo, start_monte_carlo
from rbctrl.experiments.options import DEFAULT_EXPERIMENT, ExperimentOptions
from rbctrl.experiments.scaling import start_pose
from rbctrl.experiments.scenarios import (
    ExperimentResult,
    run_circle,
    run_disturbance,
    run_step,
)
from rbctrl.model.robot import Robot

__all__ = ["EXPERIMENTS", "check_experiment", "run_one", "start_montecarlo"]

#: The experiments, in the paper's order.
EXPERIMENTS = ("step", "circle", "disturbance", "montecarlo")


def check_experiment(experiment: str, *, allow_all: bool = False) -> tuple[str, ...]:
    """The experiments named by ``experiment`` (``"all"``: every one, when allowed).

    Raises
    ------
    SimulationError
        An unknown name.
    """
    if allow_all and experiment == "all":
        return EXPERIMENTS
    if experiment not in EXPERIMENTS:
        choices = ", ".join(EXPERIMENTS) + (" or all" if allow_all else "")
        raise SimulationError(
            f"unknown experiment {experiment!r}; choose from {choices}", value=experiment
        )
    return (experiment,)


def run_one(
    robot: Robot,
    experiment: str,
    controllers: Sequence[Controller],
    options: ExperimentOptions = DEFAULT_EXPERIMENT,
    *,
    executor: Executor | None = None,
    progress: bool = False,
) -> ExperimentResult | MonteCarloResult:
    """Run one experiment of Section 6.2 for every controller on the nonlinear ``robot``.

    Parameters
    ----------
    robot : Robot
        The plant, and the model of every controller's computed torque, Eq. (10).
    experiment : str
        ``"step"``, ``"circle"``, ``"disturbance"`` or ``"montecarlo"``.
    controllers : sequence of Controller
        What to run, each under its own name.
    options : ExperimentOptions
        Horizons, sensor noise, Monte Carlo plants and the seed.
    executor : concurrent.futures.Executor, optional
        Runs the Monte Carlo plants (default: in this process).
    progress : bool
        A progress bar for the Monte Carlo plants.

    Raises
    ------
    SimulationError
        An unknown experiment.
    InvalidInputError
        Controllers that are not :class:`Controller` values or share a name.
    """
    check_experiment(experiment)
    if experiment == "montecarlo":
        pending = start_montecarlo(robot, controllers, options, executor=executor)
        return pending.result(progress=progress)
    named = gains(controllers)
    seed = options.seed
    q0 = start_pose(robot, seed=seed)
    if experiment == "step":
        return run_step(robot, named, q0=q0, duration=options.step_duration, seed=seed)
    if experiment == "circle":
        extra = {}
        if options.noise is not None:
            from rbctrl.simulation.simulator import SensorNoise

            extra["noise"] = SensorNoise(options.noise, 10 * options.noise)
        return run_circle(robot, named, q0=q0, turns=options.turns, seed=seed, **extra)
    return run_disturbance(robot, named, q0=q0, duration=options.disturbance_duration, seed=seed)


def start_montecarlo(
    robot: Robot,
    controllers: Sequence[Controller],
    options: ExperimentOptions = DEFAULT_EXPERIMENT,
    *,
    executor: Executor | None = None,
) -> PendingMonteCarlo:
    """Submit the ``"montecarlo"`` experiment of :func:`run_one` and return at once (its
    ``result()`` is what :func:`run_one` returns), so that the other experiments of a run
    overlap the Monte Carlo plants."""
    named = gains(controllers)
    q0 = start_pose(robot, seed=options.seed)
    return start_monte_carlo(
        robot,
        named,
        n_plants=options.plants,
        q0=np.asarray(q0, float),
        seed=options.seed,
        duration=options.step_duration,
        executor=executor,
    )
