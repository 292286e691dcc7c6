"""rbctrl.model.robot."""
