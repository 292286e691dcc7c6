"""Values published in the paper, kept beside ours for comparison.

Lara-Molina, Koroishi, Cavalini & Steffen, "Robust H∞ computed torque control of robot
manipulators": Table 1 (identified parameters), Tables 2–4 (bounds of η, λ, φ),
Eq. (39) (their H∞ gain), Section 6.1 (PD gains).
"""

from __future__ import annotations

import numpy as np

__all__ = ["PAPER_K", "TABLE1", "TABLE2", "TABLE3", "TABLE4"]

#: Table 1: name → (mean, σ [%]).
TABLE1 = {
    "link1.mass": (0.2504, 0.0653),
    "joint1.friction": (0.9785, 0.2602),
    "joint1.damping": (1.0034, 0.0455),
    "link2.mass": (0.2498, 0.0291),
    "joint2.friction": (0.9869, 0.2611),
    "joint2.damping": (1.0018, 0.0385),
}

#: Table 2: min and max of η = M⁻¹M̂.
TABLE2 = {
    "min": np.array([[0.9994, 0.0], [-0.0018, 0.9997]]),
    "max": np.array([[1.0006, 0.0], [0.0016, 1.0003]]),
}

#: Table 3: min and max of λ = M⁻¹(h − ĥ) [rad/s²].
TABLE3 = {
    "min": np.array([-0.0007216, -0.0001768]),
    "max": np.array([0.0007216, 0.0001768]),
}

#: Table 4: min and max of φ = M⁻¹ [1/(kg·m²)].
TABLE4 = {
    "min": np.array([[32.0, -128.0], [-128.0, 64.0]]),
    "max": np.array([[64.0, 0.0], [0.0, 320.0]]),
}

#: Eq. (39): the paper's H∞ gain (read with u = −K x, see rbctrl.control.baselines).
PAPER_K = np.array(
    [
        [115.9557, -60.8995, 46.6925, -25.0189],
        [54.4661, 275.7196, 22.9276, 111.5929],
    ]
)
PAPER_K.setflags(write=False)
