"""What :func:`rbctrl.urdf_safety.checks.validate_urdf` reports about a URDF it accepted.

Frozen, JSON-serialisable records: one :class:`JointInfo` per ``<joint>``, one
:class:`LinkInfo` per ``<link>`` (both in document order), gathered in a
:class:`UrdfReport` together with the file's real path, package dirs and SHA-256.
Units follow the URDF: lengths [m], angles [rad], masses [kg], inertias [kg·m²].
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from rbctrl.core.io import to_jsonable

__all__ = ["JointInfo", "LinkInfo", "UrdfReport"]


@dataclass(frozen=True)
class JointInfo:
    """One ``<joint>`` as Pinocchio will read it.

    Attributes:
        name, type, parent, child: names; ``type`` is one of revolute, prismatic,
            continuous, fixed.
        origin_xyz [m], origin_rpy [rad]: pose of the child frame in the parent frame.
        axis: axis as written (not normalised), default (1, 0, 0) [-].
        lower, upper: position limits [rad] or [m] for revolute / prismatic joints (a
            missing bound defaults to 0 as in urdfdom); None for continuous and fixed
            joints and when the ``<limit>`` gives neither bound.
        effort [N·m] or [N], velocity [rad/s] or [m/s]: from ``<limit>``, None if absent.
        damping [N·m·s/rad] or [N·s/m], friction [N·m] or [N]: ``<dynamics>``, default 0.
        mimic: name of the joint this one mimics, or None.
    """

    name: str
    type: str
    parent: str
    child: str
    origin_xyz: tuple[float, float, float]
    origin_rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    damping: float
    friction: float
    mimic: str | None


@dataclass(frozen=True)
class LinkInfo:
    """One ``<link>``.

    Attributes:
        name: link name.
        mass: [kg], None without ``<inertial>``.
        com [m], com_rpy [rad]: pose of the inertial frame in the link frame, or None.
        inertia: (ixx, ixy, ixz, iyy, iyz, izz) about the COM in the inertial frame
            [kg·m²], or None.
        has_visual, has_collision: whether ``<visual>`` / ``<collision>`` elements exist.
        mesh_files: resolved, confined real paths of the visual and collision meshes,
            without duplicates, in document order.
        missing_meshes: ``(filename, reason)`` of each mesh that could not be used (only
            recorded by ``validate_urdf(..., defer=True)``; otherwise such a mesh raises).
        inertia_problem: why the ``<inertial>`` fails the physical checks, when
            ``defer=True`` left the verdict to the composite body it ends up in; else None.
    """

    name: str
    mass: float | None
    com: tuple[float, float, float] | None
    com_rpy: tuple[float, float, float] | None
    inertia: tuple[float, float, float, float, float, float] | None
    has_visual: bool
    has_collision: bool
    mesh_files: tuple[Path, ...]
    missing_meshes: tuple[tuple[str, str], ...] = ()
    inertia_problem: str | None = None


@dataclass(frozen=True)
class UrdfReport:
    """What :func:`validate_urdf` found; joints and links in document order.

    Attributes:
        path: real path of the URDF file.
        name: robot name.
        root_link: the one link without a parent.
        joints, links: :class:`JointInfo` and :class:`LinkInfo` records.
        package_dirs: package dirs used to resolve ``package://`` meshes (real paths).
        sha256: hex SHA-256 of the validated bytes, to tie results to this exact file.
        warnings: what was accepted although unusual (e.g. a massless fixed base).
        meshes: ``<mesh filename>`` as written → its checked bytes
            (:class:`rbctrl.urdf_safety.meshes.CheckedMesh`), read once at validation;
            what is drawn (not in :meth:`to_dict`).
    """

    path: Path
    name: str
    root_link: str
    joints: tuple[JointInfo, ...]
    links: tuple[LinkInfo, ...]
    package_dirs: tuple[Path, ...]
    sha256: str
    warnings: tuple[str, ...] = ()
    meshes: Mapping[str, object] = field(default_factory=dict, repr=False, compare=False)

    @property
    def movable_joints(self) -> tuple[JointInfo, ...]:
        """Non-fixed joints, in document order."""
        return tuple(j for j in self.joints if j.type != "fixed")

    @property
    def mesh_files(self) -> tuple[Path, ...]:
        """Every resolved mesh file once, in document order."""
        return tuple(dict.fromkeys(f for link in self.links for f in link.mesh_files))

    @property
    def missing_meshes(self) -> tuple[tuple[str, str], ...]:
        """``(filename, reason)`` of every unusable mesh once, in document order."""
        return tuple(dict((f, r) for link in self.links for f, r in link.missing_meshes).items())

    def joint(self, name: str) -> JointInfo:
        """The joint called ``name`` (KeyError if absent)."""
        return {j.name: j for j in self.joints}[name]

    def link(self, name: str) -> LinkInfo:
        """The link called ``name`` (KeyError if absent)."""
        return {lk.name: lk for lk in self.links}[name]

    def to_dict(self) -> dict:
        """JSON-serialisable dict (paths as strings, tuples as lists)."""
        return to_jsonable(asdict(replace(self, meshes={})))
