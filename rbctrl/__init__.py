"""rbctrl: certified robust H-infinity computed-torque control from a URDF."""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["__version__"]
