"""The ``design.json`` contract between ``rbctrl design`` and ``rbctrl simulate``.

Its required keys are :data:`REQUIRED_KEYS`; matrices are nested lists, the vertices carry
B = [0; η] and B1 = [0; φ] as in Eq. (21), and :data:`CONVENTION` states the sign convention
x = [e; ė], e = θᵈ − θ, u = −K x. :func:`load_design` reads a file back and rebuilds its robot.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rbctrl.core.io import read_json
from rbctrl.errors import DesignFileError
from rbctrl.model.robot import Robot

__all__ = ["CONVENTION", "REQUIRED_KEYS", "LoadedDesign", "load_design"]

CONVENTION = "x = [e; de], e = q_ref - q, u = -K x"
REQUIRED_KEYS = {
    "robot": ("name", "urdf", "nv", "joints"),
    "controller": ("K", "gamma", "status", "solver"),
    "baselines": ("pd",),
}


@dataclass(frozen=True)
class LoadedDesign:
    """A design.json read back: the robot it is for and the gains to compare."""

    robot: Robot
    gains: dict[str, np.ndarray]
    data: dict
    path: Path | None = None


def load_design(path: str | os.PathLike[str]) -> LoadedDesign:
    """Read design.json, check its keys, rebuild its robot and check the robot matches.

    Raises:
        DesignFileError: Unreadable, missing keys, non-finite gains, or another robot.
    """
    data = read_json(path, what="design file")
    for block, keys in REQUIRED_KEYS.items():
        if not isinstance(data.get(block), dict):
            raise DesignFileError(f"{path}: missing block {block!r}", value=block)
        missing = [k for k in keys if k not in data[block]]
        if missing:
            raise DesignFileError(f"{path}: {block} lacks keys {missing}", value=missing)
    info = data["robot"]
    src = Path(info["urdf"])
    robot = Robot.from_urdf(
        src, package_dirs=info.get("package_dirs") or None, tip=info.get("tip"), name=info["name"]
    )
    if robot.nv != info["nv"] or list(robot.joint_names) != list(info["joints"]):
        raise DesignFileError(
            f"{path} is for joints {info['joints']}, but {src} has {list(robot.joint_names)}",
            value=info["joints"],
        )
    gains = {"hinf": data["controller"]["K"]}
    gains.update({name: b["K"] for name, b in data["baselines"].items()})
    out = {}
    for name, K in gains.items():
        try:
            arr = np.asarray(K, dtype=float)
        except (TypeError, ValueError) as exc:
            raise DesignFileError(f"{path}: gain {name!r} is not numeric", value=name) from exc
        if arr.shape != (robot.nv, 2 * robot.nv) or not np.all(np.isfinite(arr)):
            raise DesignFileError(
                f"{path}: gain {name!r} must be a finite {robot.nv}x{2 * robot.nv} matrix",
                value=name,
            )
        out[name] = arr
    return LoadedDesign(robot, out, data, Path(path).absolute())
