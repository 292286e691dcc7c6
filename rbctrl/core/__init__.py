"""rbctrl.core."""
