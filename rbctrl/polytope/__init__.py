"""rbctrl.polytope.build."""
