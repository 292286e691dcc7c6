"""rbctrl.workflow."""
