"""Simulation benchmark for ``benchmarks/run.py``: the RR closed loop against Pinocchio alone."""

from __future__ import annotations

import math
import time

import numpy as np
import pinocchio as pin

from rbctrl.control.controller import ComputedTorque
from rbctrl.control.paper import PAPER_K
from rbctrl.model.robot import Robot
from rbctrl.simulation.inverse_kinematics import circle_trajectory, planar_rr
from rbctrl.simulation.simulator import simulate
from rbctrl.simulation.trajectories import Circle

__all__ = ["benchmark_simulation"]


def benchmark_simulation(duration: float = 10.0, dt: float = 1e-3, repeats: int = 3) -> dict:
    """Speed of the RR closed loop (paper's K, circle, 1 kHz, RK4, one core).

    Returns:
        ``sim_rr_realtime_factor`` (simulated seconds per wall second, best of
        ``repeats``), ``pinocchio_floor_ratio`` (wall time over the time of the same
        Pinocchio calls alone: 4 ABA + 1 RNEA per tick), and the raw timings [s].
    """
    robot = Robot.from_name("rr_planar")
    arm = planar_rr(robot)
    circle = Circle(arm.origin + 0.3 * arm.axis1, arm.axis1, arm.axis2, 0.1, 4.0)
    traj = circle_trajectory(robot, circle)
    ctrl = ComputedTorque(robot, PAPER_K, name="paper")
    wall = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        simulate(robot, ctrl, traj, duration=duration, dt=dt)
        wall = min(wall, time.perf_counter() - t0)
    n_ticks = round(duration / dt)
    m, d = robot.model, robot.model.createData()
    q, v, x = np.array([0.1, 0.2]), np.array([0.3, 0.4]), np.array([0.5, 0.6])
    floor = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n_ticks):
            pin.rnea(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
        floor = min(floor, time.perf_counter() - t0)
    return {
        "sim_rr_realtime_factor": duration / wall,
        "pinocchio_floor_ratio": wall / floor,
        "sim_rr_wall_s": wall,
        "pinocchio_floor_s": floor,
        "ticks": n_ticks,
        "dt_s": dt,
    }
