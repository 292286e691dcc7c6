"""Closed-loop simulation: the plant with stick-slip friction (:mod:`.plant`), the
zero-order-hold loop (:mod:`.loop`), :func:`~rbctrl.simulation.simulator.simulate`
(:mod:`.simulator`), reference trajectories (:mod:`.trajectories`) and the workspace circle
mapped to joint space (:mod:`.inverse_kinematics`).
"""
