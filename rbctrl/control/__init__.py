"""rbctrl.control."""
