"""rbctrl.uncertainty.spec."""
