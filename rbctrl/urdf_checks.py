"""Untrusted-URDF validation, run before Pinocchio sees the file.

Pinocchio (measured on pin 4.1) silently accepts negative or NaN masses, zero joint axes,
indefinite inertias and links with two parents, segfaults on chains of ≥ 4000 links, needs
memory cubic in the joint count, hangs on a FIFO, and resolves ``package://`` through
``ROS_PACKAGE_PATH``. :func:`validate_urdf` refuses all of these with a specific
:class:`~rbctrl.errors.UrdfError` subclass whose message names the element and the value:

=========================================================  ================================
check                                                      error
=========================================================  ================================
regular file, ≤ :data:`MAX_URDF_BYTES`                       :class:`UrdfFileError`
strict XML, no DTD / entities, root ``<robot>``              :class:`UrdfXmlError`
names unique, links exist, one parent, one root, no cycle,  :class:`UrdfStructureError`
≤ :data:`MAX_JOINTS` joints, required elements present
finite numbers, mass, inertia, axis, limits, dynamics        :class:`UrdfValueError`
joint type in revolute / prismatic / continuous / fixed      :class:`UrdfJointTypeError`
mesh files confined to the robot's package                   :class:`UnsafePathError`
(missing mesh file: :class:`UrdfFileError`)
=========================================================  ================================

Inertia. For a given ``<inertial>`` with mass :math:`m > 0` the rotational inertia
:math:`J` (about the COM) must be physically realisable by a mass density: :math:`J` is
positive semi-definite and its principal moments satisfy the triangle inequality
:math:`\\lambda_i + \\lambda_j \\ge \\lambda_k`, equivalently
:math:`\\Sigma = \\tfrac12 \\operatorname{tr}(J) I - J \\succeq 0` (Wensing, Kim & Slotine
(2017), "Linear matrix inequalities for physically consistent inertial parameter
identification"). Both tests allow a violation of :data:`INERTIA_RTOL` ·
:math:`\\operatorname{tr}(J)`, which absorbs the rounding of URDF decimals printed with
6-7 significant digits. Measured margins (smallest :math:`\\min_k(\\lambda_i+\\lambda_j-
\\lambda_k)/\\operatorname{tr}J`): panda ``panda_link2`` 2.8e-5, ur5 6.6e-3, z1 1.3e-2,
kinova 3.6e-2, so100 3.7e-2, xarm7 6.8e-2, so no required arm comes near the tolerance.
A point mass (:math:`J = 0`) is valid. ``mass = 0`` with :math:`J = 0` is the xacro idiom
for "no inertia" (ur5 ``tool0``, panda ``panda_link8``) and is accepted like a missing
``<inertial>``; ``mass = 0`` with :math:`J \\ne 0` is refused.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import defusedxml
import defusedxml.ElementTree as DET
import numpy as np

from rbctrl.errors import (
    UrdfFileError,
    UrdfJointTypeError,
    UrdfStructureError,
    UrdfValueError,
    UrdfXmlError,
)
from rbctrl.urdf_paths import (
    MAX_URDF_BYTES,
    infer_package_dirs,
    package_name,
    read_untrusted_file,
    resolve_mesh_path,
)

__all__ = [
    "INERTIA_RTOL",
    "MAX_JOINTS",
    "MAX_URDF_BYTES",
    "JointInfo",
    "LinkInfo",
    "UrdfReport",
    "resolve_mesh_path",
    "validate_urdf",
]

#: Largest number of ``<joint>`` elements (fixed ones included). Pinocchio's ``createData``
#: memory grows cubically (400 joints ≈ 4 GB) and its parser segfaults near 4000 links.
MAX_JOINTS = 256
#: XML nesting and size caps; example-robot-data peaks at depth 7 and 3851 elements.
MAX_XML_DEPTH = 32
MAX_XML_ELEMENTS = 100_000
#: Relative tolerance on the PSD and triangle tests of the inertia, times tr(J).
INERTIA_RTOL = 1e-6
#: Joint axes with a Euclidean norm below this are "zero" [-].
AXIS_MIN_NORM = 1e-12

_FLOAT = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
_SHAPES = {"box": (), "cylinder": ("radius", "length"), "sphere": ("radius",), "mesh": ()}


_ALLOWED_TYPES = ("revolute", "prismatic", "continuous", "fixed")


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
    """

    name: str
    mass: float | None
    com: tuple[float, float, float] | None
    com_rpy: tuple[float, float, float] | None
    inertia: tuple[float, float, float, float, float, float] | None
    has_visual: bool
    has_collision: bool
    mesh_files: tuple[Path, ...]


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
    """

    path: Path
    name: str
    root_link: str
    joints: tuple[JointInfo, ...]
    links: tuple[LinkInfo, ...]
    package_dirs: tuple[Path, ...]
    sha256: str

    @property
    def movable_joints(self) -> tuple[JointInfo, ...]:
        """Non-fixed joints, in document order."""
        return tuple(j for j in self.joints if j.type != "fixed")

    @property
    def mesh_files(self) -> tuple[Path, ...]:
        """Every resolved mesh file once, in document order."""
        return tuple(dict.fromkeys(f for link in self.links for f in link.mesh_files))

    def joint(self, name: str) -> JointInfo:
        """The joint called ``name`` (KeyError if absent)."""
        return {j.name: j for j in self.joints}[name]

    def link(self, name: str) -> LinkInfo:
        """The link called ``name`` (KeyError if absent)."""
        return {lk.name: lk for lk in self.links}[name]

    def to_dict(self) -> dict:
        """JSON-serialisable dict (paths as strings)."""

        def plain(obj):
            if isinstance(obj, dict):
                return {k: plain(v) for k, v in obj.items()}
            if isinstance(obj, (list, tuple)):
                return [plain(v) for v in obj]
            return str(obj) if isinstance(obj, Path) else obj

        return plain(asdict(self))


def validate_urdf(
    path: str | os.PathLike[str], package_dirs: Sequence[str | os.PathLike[str]] | None = None
) -> UrdfReport:
    """Validate an untrusted URDF and describe it; raise on the first defect.

    Args:
        path: the URDF file.
        package_dirs: folders that contain package folders (e.g. ``.../share`` containing
            ``example-robot-data/``), searched for ``package://NAME/...`` meshes. ``None``
            infers them from the URDF's location only: for ``package://NAME``, the parent of
            the nearest enclosing folder named ``NAME`` (see
            :func:`rbctrl.urdf_paths.infer_package_dirs`). ``ROS_PACKAGE_PATH`` is never read.

    Returns:
        A :class:`UrdfReport`; pass ``report.package_dirs`` on to Pinocchio explicitly.

    Raises:
        UrdfError: one of the subclasses listed in the module docstring.
    """
    urdf_path = Path(os.path.realpath(os.fspath(path)))
    data = read_untrusted_file(path)
    root = _parse_xml(data, str(urdf_path))
    if root.tag != "robot":
        raise UrdfXmlError(f"root element is <{root.tag}>, expected <robot>", element=root.tag)
    robot = _name(root, "robot")
    link_elems, joint_elems = root.findall("link"), root.findall("joint")
    if len(joint_elems) > MAX_JOINTS or len(link_elems) > MAX_JOINTS + 1:
        raise UrdfStructureError(
            f"robot {robot!r}: {len(joint_elems)} joints / {len(link_elems)} links exceed the "
            f"limit of {MAX_JOINTS} joints",
            element=f"robot '{robot}'",
            value=len(joint_elems),
        )
    link_names = [_name(e, "link") for e in link_elems]
    kinds = [_check_joint_type(e.get("type"), _name(e, "joint")) for e in joint_elems]
    edges = [
        (_name(e, "joint"), _link_ref(e, "parent"), _link_ref(e, "child")) for e in joint_elems
    ]
    root_link = _check_tree(link_names, edges)
    joints = tuple(_joint(e, k, p, c) for e, k, (_, p, c) in zip(joint_elems, kinds, edges))
    movable = {j.name for j in joints if j.type != "fixed"}
    for j in joints:
        if j.mimic is not None and j.mimic not in movable:
            raise UrdfStructureError(
                f"joint {j.name!r}: <mimic joint={j.mimic!r}> names no movable joint",
                element=f"joint '{j.name}'",
                value=j.mimic,
            )
    for mat in root.findall("material"):
        _material(mat, "robot")
    urdf_dir = urdf_path.parent
    meshes = [m.get("filename") for e in link_elems for m in _mesh_elems(e)]
    if package_dirs is None:
        names = [n for n in (package_name(f) for f in meshes if f) if n]
        dirs = infer_package_dirs(urdf_dir, dict.fromkeys(names))
    else:
        if isinstance(package_dirs, (str, bytes, os.PathLike)):  # one dir, not its characters
            package_dirs = [package_dirs]
        dirs = tuple(_package_dir(p) for p in package_dirs)
    links = tuple(_link(e, n, urdf_dir, dirs) for e, n in zip(link_elems, link_names))
    digest = hashlib.sha256(data).hexdigest()
    return UrdfReport(urdf_path, robot, root_link, joints, links, dirs, digest)


def _parse_xml(data: bytes, where: str) -> ET.Element:
    try:
        root = DET.fromstring(data, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except defusedxml.DefusedXmlException as exc:
        raise UrdfXmlError(
            f"URDF {where!r}: DTDs and entities are refused ({type(exc).__name__}: {exc})",
            element=where,
        ) from exc
    except ET.ParseError as exc:
        raise UrdfXmlError(f"URDF {where!r}: malformed XML ({exc})", element=where) from exc
    count, stack = 0, [(root, 1)]
    while stack:  # tinyxml-based parsers recurse per nesting level
        elem, depth = stack.pop()
        count += 1
        if depth > MAX_XML_DEPTH or count > MAX_XML_ELEMENTS:
            raise UrdfXmlError(
                f"URDF {where!r}: XML deeper than {MAX_XML_DEPTH} levels or with more than "
                f"{MAX_XML_ELEMENTS} elements (at <{elem.tag}>)",
                element=elem.tag,
            )
        stack.extend((kid, depth + 1) for kid in elem)
    return root


def _name(elem: ET.Element, what: str) -> str:
    name = elem.get("name")
    if not name or not name.strip():
        raise UrdfStructureError(f"a <{what}> element has no name", element=what, value=name)
    return name


def _link_ref(joint: ET.Element, tag: str) -> str:
    where = f"joint '{joint.get('name')}'"
    ref = _one(joint, tag, where, required=True).get("link")
    if not ref:
        raise UrdfStructureError(f"{where}: <{tag}> has no link attribute", element=where)
    return ref


def _one(elem: ET.Element, tag: str, where: str, required: bool = False) -> ET.Element | None:
    found = elem.findall(tag)
    if len(found) > 1 or (required and not found):
        raise UrdfStructureError(
            f"{where}: expected {'exactly' if required else 'at most'} one <{tag}>, "
            f"found {len(found)}",
            element=where,
            value=len(found),
        )
    return found[0] if found else None


def _number(text: str, where: str, attr: str) -> float:
    s = text.strip()
    if _NONFINITE.fullmatch(s):
        raise UrdfValueError(f"{where}: {attr}={text!r} is not finite", element=where, value=s)
    if not _FLOAT.fullmatch(s):
        raise UrdfValueError(f"{where}: {attr}={text!r} is not a number", element=where, value=s)
    value = float(s)
    if not math.isfinite(value):
        raise UrdfValueError(f"{where}: {attr}={text!r} overflows", element=where, value=s)
    return value


def _attr(elem: ET.Element | None, attr: str, where: str, default: float | None = None):
    """Finite float of ``elem[attr]``; ``default`` if absent (absent and no default raises)."""
    text = None if elem is None else elem.get(attr)
    if text is None:
        if default is None and elem is not None:
            raise UrdfValueError(f"{where}: missing attribute {attr!r}", element=where)
        return default
    return _number(text, where, attr)


def _vector(elem: ET.Element | None, attr: str, where: str, n: int = 3, default=None) -> tuple:
    text = None if elem is None else elem.get(attr)
    if text is None:
        if default is None:
            raise UrdfValueError(f"{where}: missing attribute {attr!r}", element=where)
        return tuple(default)
    parts = text.split()
    if len(parts) != n:
        raise UrdfValueError(
            f"{where}: {attr}={text!r} must have {n} numbers", element=where, value=text
        )
    return tuple(_number(p, where, attr) for p in parts)


def _origin(elem: ET.Element, where: str) -> tuple[tuple, tuple]:
    origin = _one(elem, "origin", where)
    zero = (0.0, 0.0, 0.0)
    return (
        _vector(origin, "xyz", f"{where} <origin>", default=zero),
        _vector(origin, "rpy", f"{where} <origin>", default=zero),
    )


def _nonneg(value: float | None, where: str, attr: str) -> None:
    if value is not None and value < 0:
        raise UrdfValueError(f"{where}: {attr}={value} must be >= 0", element=where, value=value)


def _joint(elem: ET.Element, kind: str, parent: str, child: str) -> JointInfo:
    name = elem.get("name")
    where = f"joint '{name}'"
    xyz, rpy = _origin(elem, where)
    axis = _vector(_one(elem, "axis", where), "xyz", f"{where} <axis>", default=(1.0, 0.0, 0.0))
    if kind != "fixed" and math.hypot(*axis) < AXIS_MIN_NORM:
        raise UrdfValueError(f"{where}: axis {axis} is zero", element=where, value=axis)
    limit = _one(elem, "limit", where, required=kind in ("revolute", "prismatic"))
    lwhere = f"{where} <limit>"
    lower, upper = _attr(limit, "lower", lwhere, math.nan), _attr(limit, "upper", lwhere, math.nan)
    effort, velocity = _attr(limit, "effort", lwhere), _attr(limit, "velocity", lwhere)
    _nonneg(effort, lwhere, "effort")
    _nonneg(velocity, lwhere, "velocity")
    if kind in ("revolute", "prismatic") and not (math.isnan(lower) and math.isnan(upper)):
        # urdfdom defaults a missing bound to 0
        lower, upper = np.nan_to_num([lower, upper]).tolist()
        if not lower < upper:
            raise UrdfValueError(
                f"{lwhere}: lower={lower} must be < upper={upper}",
                element=lwhere,
                value=(lower, upper),
            )
    else:
        lower = upper = None
    dyn, dwhere = _one(elem, "dynamics", where), f"{where} <dynamics>"
    damping, friction = _attr(dyn, "damping", dwhere, 0.0), _attr(dyn, "friction", dwhere, 0.0)
    _nonneg(damping, dwhere, "damping")
    _nonneg(friction, dwhere, "friction")
    safety = _one(elem, "safety_controller", where)
    for key in ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"):
        _attr(safety, key, f"{where} <safety_controller>", 0.0)
    calib = _one(elem, "calibration", where)
    for key in ("rising", "falling"):
        _attr(calib, key, f"{where} <calibration>", 0.0)
    mimic = _one(elem, "mimic", where)
    if mimic is not None:
        for key in ("multiplier", "offset"):
            _attr(mimic, key, f"{where} <mimic>", 0.0)
        if not mimic.get("joint"):
            raise UrdfStructureError(f"{where}: <mimic> has no joint attribute", element=where)
    return JointInfo(
        name, kind, parent, child, xyz, rpy, axis, lower, upper, effort, velocity,
        damping, friction, None if mimic is None else mimic.get("joint"),
    )  # fmt: skip


def _link(elem: ET.Element, name: str, urdf_dir: Path, dirs: Sequence[Path]) -> LinkInfo:
    where = f"link '{name}'"
    mass = com = rpy = inertia = None
    inertial = _one(elem, "inertial", where)
    if inertial is not None:
        iwhere = f"{where} <inertial>"
        com, rpy = _origin(inertial, iwhere)
        mass = _attr(_one(inertial, "mass", iwhere, required=True), "value", f"{iwhere} <mass>")
        inertia_elem = _one(inertial, "inertia", iwhere, required=True)
        inertia = tuple(_attr(inertia_elem, k, f"{iwhere} <inertia>") for k in _INERTIA_KEYS)
        _check_inertia(iwhere, mass, inertia)
    for tag in ("visual", "collision"):
        for shape in elem.findall(tag):
            _geometry(shape, f"{where} <{tag}>")
    for mat in elem.iter("material"):
        _material(mat, where)
    files = tuple(dict.fromkeys(resolve_mesh_path(m.get("filename"), urdf_dir, dirs)
                                for m in _mesh_elems(elem)))  # fmt: skip
    return LinkInfo(
        name, mass, com, rpy, inertia, bool(elem.findall("visual")),
        bool(elem.findall("collision")), files,
    )  # fmt: skip


def _check_inertia(where: str, mass: float, six: tuple) -> None:
    """Mass > 0 and J PSD with the triangle inequality (module doc), or m = 0 with J = 0."""
    if mass <= 0 and not (mass == 0 and not any(six)):
        raise UrdfValueError(
            f"{where}: mass={mass} [kg] must be > 0 (or 0 with zero inertia)",
            element=where,
            value=mass,
        )
    ixx, ixy, ixz, iyy, iyz, izz = six
    J = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    lam = np.linalg.eigvalsh(J)
    trace = float(lam.sum())
    tol = INERTIA_RTOL * abs(trace)
    if lam[0] < -tol:
        raise UrdfValueError(
            f"{where}: inertia is not positive semi-definite, eigenvalues {lam.tolist()} [kg·m²]",
            element=where,
            value=six,
        )
    if 0.5 * trace - lam[2] < -tol:  # Σ = tr(J)/2·I − J ⪰ 0
        raise UrdfValueError(
            f"{where}: principal moments {lam.tolist()} [kg·m²] violate the triangle "
            f"inequality λ1 + λ2 >= λ3",
            element=where,
            value=six,
        )


def _geometry(shape: ET.Element, where: str) -> None:
    _origin(shape, where)
    geom = _one(shape, "geometry", where, required=True)
    kids = list(geom)
    if len(kids) != 1 or kids[0].tag not in _SHAPES:
        raise UrdfStructureError(
            f"{where} <geometry>: expected one of {sorted(_SHAPES)}, found {[k.tag for k in kids]}",
            element=where,
            value=[k.tag for k in kids],
        )
    kid, gwhere = kids[0], f"{where} <{kids[0].tag}>"
    sizes = list(_vector(kid, "size", gwhere)) if kid.tag == "box" else []
    sizes += [_attr(kid, key, gwhere) for key in _SHAPES[kid.tag]]
    for value in sizes:
        _nonneg(value, gwhere, "size")
    if kid.tag == "mesh":
        if not kid.get("filename"):
            raise UrdfValueError(f"{gwhere}: missing attribute 'filename'", element=gwhere)
        _vector(kid, "scale", gwhere, default=(1.0, 1.0, 1.0))


def _material(mat: ET.Element, where: str) -> None:
    for color in mat.findall("color"):
        _vector(color, "rgba", f"{where} <material '{mat.get('name')}'>", n=4)


def _mesh_elems(link: ET.Element) -> list[ET.Element]:
    return [m for tag in ("visual", "collision") for m in link.findall(f"{tag}/geometry/mesh")]


def _package_dir(path: str | os.PathLike[str]) -> Path:
    real = Path(os.path.realpath(os.fspath(path)))
    if not real.is_dir():
        raise UrdfFileError(f"package dir {os.fspath(path)!r} is not a directory", element=path)
    return real


def _check_joint_type(kind: str | None, name: str) -> str:
    if kind not in _ALLOWED_TYPES:
        why = " (floating-base and planar joints are not supported)" if kind in (
            "floating", "planar") else ""  # fmt: skip
        raise UrdfJointTypeError(
            f"joint {name!r}: type {kind!r} is not one of {list(_ALLOWED_TYPES)}{why}",
            element=f"joint '{name}'",
            value=kind,
        )
    return kind


def _check_tree(links: Sequence[str], edges: Sequence[tuple[str, str, str]]) -> str:
    """Unique names, known links, one parent per link, one root, no cycle; returns the root."""
    for what, names in (("link", links), ("joint", [e[0] for e in edges])):
        seen: set[str] = set()
        for n in names:
            if n in seen:
                raise UrdfStructureError(
                    f"duplicate {what} name {n!r}", element=f"{what} '{n}'", value=n
                )
            seen.add(n)
    known, parent_of = set(links), {}
    for joint, parent, child in edges:
        where = f"joint '{joint}'"
        for role, link in (("parent", parent), ("child", child)):
            if link not in known:
                raise UrdfStructureError(
                    f"{where}: {role} link {link!r} does not exist", element=where, value=link
                )
        if child in parent_of:
            raise UrdfStructureError(
                f"link {child!r} has two parents: joint {parent_of[child][0]!r} and {joint!r}",
                element=where,
                value=child,
            )
        parent_of[child] = (joint, parent)
    roots = [n for n in links if n not in parent_of]
    if len(roots) != 1:
        raise UrdfStructureError(
            f"expected exactly one root link (a link without parent), found {roots}"
            + (" (the links form a cycle)" if not roots else ""),
            element="robot",
            value=roots,
        )
    children: dict[str, list[str]] = {}
    for _, parent, child in edges:
        children.setdefault(parent, []).append(child)
    reached, stack = {roots[0]}, [roots[0]]
    while stack:  # iterative: deep chains must not hit the recursion limit
        for child in children.get(stack.pop(), ()):
            reached.add(child)
            stack.append(child)
    if len(reached) != len(links):
        start = next(n for n in links if n not in reached)
        cycle, link = [start], parent_of[start][1]
        while link != start and link not in cycle:
            cycle.append(link)
            link = parent_of[link][1]
        cycle = cycle[cycle.index(link) :]
        raise UrdfStructureError(
            f"links {cycle} form a cycle not connected to root {roots[0]!r}",
            element=f"link '{start}'",
            value=cycle,
        )
    return roots[0]
