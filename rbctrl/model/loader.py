"""Reading an untrusted URDF into a reduced Pinocchio model, for :class:`~rbctrl.model.robot.Robot`.

The file is validated first (:mod:`rbctrl.urdf_safety`); Pinocchio then parses exactly the
bytes that were validated (their SHA-256 is compared), the tree is reduced to the serial
chain from the base to the tip, and the link inertials are read from the same bytes.

Geometry never blocks the dynamics: unusable meshes are recorded by the validation
(``defer=True``) and replaced by stand-ins when the visual model is built
(:mod:`rbctrl.model.standins`). A link whose own inertia fails the physical checks is
accepted when the body it ends up in is physical: Pinocchio merges every locked or fixed
link into the body of its nearest moving joint, and only that composite enters the
dynamics (a link welded to the world enters nothing). When the composite also fails, the
link's own message is raised. What was accepted is named in a :class:`RobotLoadWarning`.
Frame names that occur twice (a fixed joint named like its child link) are made unique by
renaming the joint frame ``<name>_joint``, so that Pinocchio can reduce the model.
"""

from __future__ import annotations

import hashlib
import os
import warnings
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from rbctrl.errors import ModelError, UrdfValueError
from rbctrl.model.chain import reduce_to_chain
from rbctrl.model.inertials import LinkParameters, link_parameters
from rbctrl.model.standins import Replacement, visual_geometry
from rbctrl.urdf_safety.checks import validate_urdf
from rbctrl.urdf_safety.geometry import build_model
from rbctrl.urdf_safety.paths import read_untrusted_file
from rbctrl.urdf_safety.report import UrdfReport
from rbctrl.urdf_safety.values import check_inertia

__all__ = ["LoadedUrdf", "RobotLoadWarning", "load_urdf"]


class RobotLoadWarning(UserWarning):
    """Something unusual was accepted while loading a robot (named in the message)."""


@dataclass(frozen=True)
class LoadedUrdf:
    """A validated URDF reduced to its serial chain.

    Attributes:
        path: Absolute path of the file.
        name: The URDF's ``<robot name>``.
        model: The reduced Pinocchio model.
        tip: End-effector frame of the chain.
        links: Dynamic parameters of the massive links.
        package_dirs: Folders searched for ``package://`` meshes.
        mesh_files: Mesh files the URDF names (resolved, validated, usable).
        visual_loader: Builds the reduced visual geometry on demand, with stand-ins for
            unusable meshes; returns ``(geometry, replacements)``.
        missing_meshes: ``(filename, reason)`` of the meshes the validation found unusable.
        locked_joints: Joints locked by the reduction (given, gripper or beyond the tip).
    """

    path: Path
    name: str
    model: pin.Model
    tip: str
    links: tuple[LinkParameters, ...]
    package_dirs: list[Path]
    mesh_files: tuple[Path, ...]
    visual_loader: Callable[[], tuple[pin.GeometryModel, tuple[Replacement, ...]]]
    missing_meshes: tuple[tuple[str, str], ...] = ()
    locked_joints: tuple[str, ...] = ()


def load_urdf(
    path: str | os.PathLike[str],
    *,
    package_dirs: Sequence[str | os.PathLike[str]] | None = None,
    locked_joints: Sequence[str] | None = None,
    tip: str | None = None,
) -> LoadedUrdf:
    """Validate a URDF, parse the validated bytes and reduce the tree to the chain to ``tip``.

    Arguments as in :meth:`rbctrl.model.robot.Robot.from_urdf`.

    Raises:
        UrdfError: The file fails validation.
        ModelError: The file changed while loading; branching tree without ``tip``.
    """
    path = Path(path).expanduser().absolute()
    report = validate_urdf(path, package_dirs=package_dirs, defer=True)
    for text in report.warnings:
        warnings.warn(text, RobotLoadWarning, stacklevel=3)
    dirs = list(report.package_dirs) or [path.parent]
    # Pinocchio parses exactly the bytes that were validated (no swap in between).
    raw = read_untrusted_file(path)
    if hashlib.sha256(raw).hexdigest() != report.sha256:
        raise ModelError(f"{path} changed while it was being loaded", value=str(path))
    full = build_model(raw, str(path))
    _unique_frame_names(full)
    coupled = {j.name for j in report.joints if j.mimic} | {
        j.mimic for j in report.joints if j.mimic
    }
    model, tip_name = reduce_to_chain(full, locked_joints=locked_joints, tip=tip, coupled=coupled)
    _check_composites(report, model)
    links = link_parameters(model, raw)
    unusable = dict(report.missing_meshes)

    def load_visuals(reduced=model, full=full):
        geom, replaced = visual_geometry(full, raw, report, unusable)  # checked bytes only
        return _reduce_geometry(full, geom, reduced), replaced

    locked = tuple(n for n in full.names[1:] if not model.existJointName(n))
    return LoadedUrdf(
        path=path,
        name=report.name,
        model=model,
        tip=tip_name,
        links=links,
        package_dirs=dirs,
        mesh_files=report.mesh_files,
        visual_loader=load_visuals,
        missing_meshes=report.missing_meshes,
        locked_joints=locked,
    )


def _unique_frame_names(model: pin.Model) -> None:
    """Rename non-BODY frames whose name repeats to ``<name>_joint`` (in place)."""
    counts = Counter(f.name for f in model.frames)
    taken = set(counts)
    for i, frame in enumerate(model.frames):
        if counts[frame.name] > 1 and frame.type != pin.FrameType.BODY:
            new = frame.name + "_joint"
            while new in taken:
                new += "_"
            taken.add(new)
            frame.name = new
            model.frames[i] = frame


def _check_composites(report: UrdfReport, model: pin.Model) -> None:
    """A link with a deferred inertia problem passes when its composite body is physical."""
    for link in report.links:
        if link.inertia_problem is None:
            continue
        if not model.existFrame(link.name, pin.FrameType.BODY):
            continue
        joint = model.frames[model.getFrameId(link.name, pin.FrameType.BODY)].parentJoint
        if joint == 0:
            warnings.warn(f"{link.inertia_problem}; accepted: link {link.name!r} is locked to "
                          "the world, so its inertia plays no part in the dynamics",
                          RobotLoadWarning, stacklevel=4)  # fmt: skip
            continue
        body = model.inertias[joint]
        J = np.asarray(body.inertia)
        six = (J[0, 0], J[0, 1], J[0, 2], J[1, 1], J[1, 2], J[2, 2])
        merged = any(
            f.parentJoint == joint and f.type == pin.FrameType.BODY and f.name != link.name
            for f in model.frames
        )
        try:
            if not merged:
                raise UrdfValueError(link.inertia_problem)
            check_inertia(f"body of joint {model.names[joint]!r}", float(body.mass), six)
        except UrdfValueError as exc:
            raise UrdfValueError(
                f"{link.inertia_problem} (it moves with joint {model.names[joint]!r}): fix "
                "the <inertial> or lock a joint so that it joins a physical body",
                element=f"link '{link.name}'",
                value=str(exc),
            ) from None
        warnings.warn(f"{link.inertia_problem}; accepted: locked into the body of joint "
                      f"{model.names[joint]!r}, whose composite inertia is physical",
                      RobotLoadWarning, stacklevel=4)  # fmt: skip


def _reduce_geometry(full: pin.Model, geom: pin.GeometryModel, reduced: pin.Model):
    """Re-attach visual geometry of the full model to the reduced model's frames."""
    if full.nq == reduced.nq and full.njoints == reduced.njoints:
        return geom
    locked = [j for j in range(1, full.njoints) if not reduced.existJointName(full.names[j])]
    _, rgeom = pin.buildReducedModel(full, geom, locked, pin.neutral(full))
    return rgeom
