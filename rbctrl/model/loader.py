"""Reading an untrusted URDF into a reduced Pinocchio model, for :class:`~rbctrl.model.robot.Robot`.

The file is validated first (:mod:`rbctrl.urdf_safety`); Pinocchio then parses exactly the
bytes that were validated (their SHA-256 is compared), the tree is reduced to the serial
chain from the base to the tip, and the link inertials are read from the same bytes.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import pinocchio as pin

from rbctrl.errors import ModelError
from rbctrl.model.chain import reduce_to_chain
from rbctrl.model.inertials import LinkParameters, link_parameters
from rbctrl.urdf_safety.checks import validate_urdf
from rbctrl.urdf_safety.geometry import build_model, build_visual_model
from rbctrl.urdf_safety.paths import read_untrusted_file

__all__ = ["LoadedUrdf", "load_urdf"]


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
        mesh_files: Mesh files the URDF names (resolved, validated).
        visual_loader: Builds the reduced visual geometry on demand.
    """

    path: Path
    name: str
    model: pin.Model
    tip: str
    links: tuple[LinkParameters, ...]
    package_dirs: list[Path]
    mesh_files: tuple[Path, ...]
    visual_loader: Callable[[], pin.GeometryModel]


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
    report = validate_urdf(path, package_dirs=package_dirs)
    dirs = list(report.package_dirs) or [path.parent]
    # Pinocchio parses exactly the bytes that were validated (no swap in between).
    raw = read_untrusted_file(path)
    if hashlib.sha256(raw).hexdigest() != report.sha256:
        raise ModelError(f"{path} changed while it was being loaded", value=str(path))
    full = build_model(raw, str(path))
    model, tip_name = reduce_to_chain(full, locked_joints=locked_joints, tip=tip)
    links = link_parameters(model, raw)

    def load_visuals(reduced=model, full=full):
        geom = build_visual_model(full, raw, report)  # checked bytes, never the paths
        return _reduce_geometry(full, geom, reduced)

    return LoadedUrdf(
        path=path,
        name=report.name,
        model=model,
        tip=tip_name,
        links=links,
        package_dirs=dirs,
        mesh_files=report.mesh_files,
        visual_loader=load_visuals,
    )


def _reduce_geometry(full: pin.Model, geom: pin.GeometryModel, reduced: pin.Model):
    """Re-attach visual geometry of the full model to the reduced model's frames."""
    if full.nq == reduced.nq and full.njoints == reduced.njoints:
        return geom
    locked = [j for j in range(1, full.njoints) if not reduced.existJointName(full.names[j])]
    _, rgeom = pin.buildReducedModel(full, geom, locked, pin.neutral(full))
    return rgeom
