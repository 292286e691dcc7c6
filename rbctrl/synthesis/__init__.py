"""rbctrl.synthesis.lmi."""
