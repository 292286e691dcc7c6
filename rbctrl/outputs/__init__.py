"""rbctrl.outputs."""
