"""Controllers: computed torque, Eq. (10) (:mod:`.controller`), the baselines of Section 6.1
(:mod:`.baselines`) and the paper's published constants (:mod:`.paper`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.control.baselines import PAPER_K as PAPER_K
    from rbctrl.control.baselines import baseline_gains as baseline_gains
    from rbctrl.control.baselines import baseline_ks as baseline_ks
    from rbctrl.control.baselines import closed_loop_gamma as closed_loop_gamma
    from rbctrl.control.baselines import is_paper_arm as is_paper_arm
    from rbctrl.control.baselines import pd_gain as pd_gain
    from rbctrl.control.controller import ComputedTorque as ComputedTorque
    from rbctrl.control.controller import check_gains as check_gains
    from rbctrl.control.controller import closed_loop_matrix as closed_loop_matrix
    from rbctrl.control.controller import closed_loop_poles as closed_loop_poles
    from rbctrl.control.named import Controller as Controller
    from rbctrl.control.named import gains as gains
    from rbctrl.control.named import pd as pd
    from rbctrl.control.paper import TABLE1 as TABLE1
    from rbctrl.control.paper import TABLE2 as TABLE2
    from rbctrl.control.paper import TABLE3 as TABLE3
    from rbctrl.control.paper import TABLE4 as TABLE4

__all__ = [
    "ComputedTorque",
    "Controller",
    "PAPER_K",
    "TABLE1",
    "TABLE2",
    "TABLE3",
    "TABLE4",
    "baseline_gains",
    "baseline_ks",
    "check_gains",
    "closed_loop_gamma",
    "closed_loop_matrix",
    "closed_loop_poles",
    "gains",
    "is_paper_arm",
    "pd",
    "pd_gain",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ComputedTorque": "controller",
        "Controller": "named",
        "PAPER_K": "baselines",
        "TABLE1": "paper",
        "TABLE2": "paper",
        "TABLE3": "paper",
        "TABLE4": "paper",
        "baseline_gains": "baselines",
        "baseline_ks": "baselines",
        "check_gains": "controller",
        "closed_loop_gamma": "baselines",
        "closed_loop_matrix": "controller",
        "closed_loop_poles": "controller",
        "gains": "named",
        "is_paper_arm": "baselines",
        "pd": "named",
        "pd_gain": "baselines",
    },
    (
        "baselines",
        "controller",
        "named",
        "paper",
    ),
)
