"""rbctrl.urdf_safety."""
