"""rbctrl.experiments.scenarios."""
