"""Where robot descriptions live: the bundled RR arm and example-robot-data's arms.

example-robot-data 6 ships URDFs and meshes only (no Python loader); its files are under
``<site-packages>/cmeel.prefix/share/example-robot-data/robots``. The package dir handed to
Pinocchio is the ``share`` folder, so that ``package://example-robot-data/robots/...``
resolves inside it and nowhere else.
"""

from __future__ import annotations

import importlib.metadata
import importlib.resources
import os
from dataclasses import dataclass
from pathlib import Path

from rbctrl.errors import ModelError

__all__ = [
    "BUNDLED_ROBOTS",
    "EXAMPLE_ROBOTS",
    "RobotSource",
    "bundled_dir",
    "example_robot_data_share",
    "locate_robot",
]


@dataclass(frozen=True)
class RobotSource:
    """Where a named robot's URDF lives.

    Attributes:
        name: Short name, e.g. ``"ur5"``.
        urdf: Absolute path of the URDF file.
        package_dirs: Folders that contain the robot's ROS package(s); empty for a URDF
            path (then they are inferred from its location, see
            :func:`rbctrl.urdf_safety.paths.infer_package_dirs`).
        uncertainty: Path of a bundled uncertainty specification, if any.
    """

    name: str
    urdf: Path
    package_dirs: tuple[Path, ...]
    uncertainty: Path | None = None


#: example-robot-data arms by short name: path below ``robots/``.
EXAMPLE_ROBOTS: dict[str, str] = {
    "ur3": "ur_description/urdf/ur3_robot.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "ur10": "ur_description/urdf/ur10_robot.urdf",
    "panda": "panda_description/urdf/panda.urdf",
    "kinova": "kinova_description/robots/kinova.urdf",
    "z1": "z1_description/urdf/z1.urdf",
    "xarm7": "xarm_description/urdf/xarm7.urdf",
}

#: Robots shipped inside rbctrl (``urdf/`` at the top of the repository, installed as
#: the data package ``rbctrl.bundled``).
BUNDLED_ROBOTS: tuple[str, ...] = ("rr_planar",)


def bundled_dir() -> Path:
    """Folder holding the bundled URDFs.

    Installed, they are the data package ``rbctrl.bundled`` (the repository's top-level
    ``urdf/`` folder, mapped by pyproject.toml); in a source checkout on ``sys.path`` they are
    ``urdf/`` itself.
    """
    candidates = []
    try:
        candidates.append(importlib.resources.files("rbctrl.bundled").joinpath("rr_planar.urdf"))
    except ModuleNotFoundError:
        pass
    candidates.append(Path(__file__).resolve().parents[2] / "urdf" / "rr_planar.urdf")
    for candidate in candidates:
        if candidate.is_file():
            return Path(str(candidate)).parent
    raise ModelError(
        "the bundled robot descriptions (rbctrl.bundled) are not installed",
        value=str(Path(__file__).resolve().parent),
    )


def example_robot_data_share() -> Path:
    """The ``share`` folder that contains ``example-robot-data/robots``.

    Raises:
        ModelError: example-robot-data is not installed.
    """
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:
        raise ModelError("example-robot-data is not installed", value=None) from exc
    for rel in ("cmeel.prefix/share", "share"):
        share = Path(str(dist.locate_file(rel)))
        if (share / "example-robot-data" / "robots").is_dir():
            return share.resolve()
    for file in dist.files or ():
        parts = Path(str(file)).parts
        if "example-robot-data" in parts and "robots" in parts:
            idx = parts.index("example-robot-data")
            share = Path(str(dist.locate_file(Path(*parts[:idx]))))
            if (share / "example-robot-data" / "robots").is_dir():
                return share.resolve()
    raise ModelError("example-robot-data's robots folder was not found", value=str(dist))


def locate_robot(name_or_path: str | os.PathLike[str]) -> RobotSource:
    """Resolve a robot name (bundled or example-robot-data) or a URDF path.

    Args:
        name_or_path: ``"rr_planar"``, an :data:`EXAMPLE_ROBOTS` key, or a path to a URDF.

    Raises:
        ModelError: The name is unknown and no such file exists; lists the known names.
    """
    text = os.fspath(name_or_path)
    if text in BUNDLED_ROBOTS:
        folder = bundled_dir()
        unc = folder / f"{text}.uncertainty.toml"
        return RobotSource(
            name=text,
            urdf=folder / f"{text}.urdf",
            package_dirs=(folder,),
            uncertainty=unc if unc.is_file() else None,
        )
    if text in EXAMPLE_ROBOTS:
        share = example_robot_data_share()
        urdf = share / "example-robot-data" / "robots" / EXAMPLE_ROBOTS[text]
        return RobotSource(name=text, urdf=urdf, package_dirs=(share,))
    path = Path(text)
    if path.suffix.lower() in (".urdf", ".xml") or os.sep in text or path.exists():
        path = path.expanduser().absolute()
        unc = path.with_suffix(".uncertainty.toml")
        return RobotSource(
            name=path.stem,
            urdf=path,
            package_dirs=(),  # inferred from the URDF's location, as by Robot.from_urdf
            uncertainty=unc if unc.is_file() else None,
        )
    known = ", ".join(sorted((*BUNDLED_ROBOTS, *EXAMPLE_ROBOTS)))
    raise ModelError(
        f"unknown robot {text!r}: give a URDF path or one of: {known}",
        value=text,
    )
