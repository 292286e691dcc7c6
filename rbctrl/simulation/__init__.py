"""rbctrl.simulation.simulator."""
