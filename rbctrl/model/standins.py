"""Visual geometry that never blocks: the URDF's usable meshes, stand-ins for the others.

:func:`visual_geometry` builds the Pinocchio visual ``GeometryModel`` of the full model from
the validated URDF bytes. A mesh that cannot be used (missing, not a regular file, empty, a
Git LFS pointer, or rejected by the mesh loader) is dropped from the ``<visual>`` elements and
its link is drawn by a *stand-in* instead, by this documented rule:

* for each child joint of the link, at position :math:`p` [m] in the link frame, a capsule
  from the link origin to :math:`p` of radius :math:`r = \\max(0.01, 0.08\\,\\lVert p
  \\rVert)` [m] (the segment between the two joint frames);
* a link without child joints (a leaf, e.g. a flange) with an ``<inertial>`` of mass
  :math:`m > 0` gets the box of the same mass and principal moments, centred on its COM:
  side :math:`a_i = \\sqrt{6 (\\lambda_j + \\lambda_k - \\lambda_i) / m}` for principal
  moments :math:`\\lambda` (a uniform cuboid has :math:`\\lambda_i = m (a_j^2 + a_k^2)/12`),
  each side clipped to [0.01, 1] [m]; otherwise a sphere of radius 0.02 [m].

Every replacement is listed as a :class:`Replacement` (link, mesh, reason); the loader
warns with the list. Stand-in geometry objects are named ``standin:<link>:<k>``.
"""

from __future__ import annotations

import os
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

__all__ = [
    "STANDIN_PREFIX",
    "Replacement",
    "replacement_summary",
    "standin_shapes",
    "visual_geometry",
]

#: Name prefix of the stand-in geometry objects.
STANDIN_PREFIX = "standin:"
_GREY = np.array([0.6, 0.6, 0.65, 1.0])


@dataclass(frozen=True)
class Replacement:
    """One mesh replaced by a stand-in: the link drawn, the mesh filename, and why."""

    link: str
    mesh: str
    reason: str

    @property
    def kind(self) -> str:
        """The reason in two words: ``Git LFS pointer``, ``missing``, ``unreadable``, …"""
        if "Git LFS pointer" in self.reason:
            return "Git LFS pointer"
        if "MAX_DRAWN_BYTES" in self.reason or "exceeds the limit" in self.reason:
            return "over a size cap"
        if " resolves outside " in self.reason:
            return "outside the package dirs (not read)"
        if " is in none of the package dirs" in self.reason:
            return "unknown package"
        if "only package:// URIs" in self.reason or "absolute path refused" in self.reason:
            return "refused path (not read)"
        if "not found" in self.reason or "does not exist" in self.reason:
            return "missing"
        if "mesh loader" in self.reason or " unreadable: " in self.reason:
            return "unreadable"
        if " refused: " in self.reason:
            return "refused (format or reference)"
        return "unusable"

    def text(self) -> str:
        """One line: ``link 'l': <reason>``."""
        return f"link {self.link!r}: {self.reason}"


def replacement_summary(replaced: tuple[Replacement, ...] | list[Replacement]) -> str:
    """``"3 meshes replaced by stand-ins: missing: a.stl, b.stl; Git LFS pointer: c.dae"``."""
    kinds: dict[str, list[str]] = {}
    for r in replaced:
        kinds.setdefault(r.kind, []).append(r.mesh.rsplit("/", 1)[-1])
    parts = [f"{k}: {', '.join(dict.fromkeys(v))}" for k, v in kinds.items()]
    return f"{len(replaced)} mesh(es) replaced by stand-ins: " + "; ".join(parts)


def _rotation_z_to(d: np.ndarray) -> np.ndarray:
    """A rotation taking the z axis onto the unit vector ``d``."""
    z = np.array([0.0, 0.0, 1.0])
    v, c = np.cross(z, d), float(z @ d)
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1.0 + c)


def standin_shapes(
    children: list[np.ndarray], mass: float | None, com: np.ndarray | None, inertia
) -> list[tuple[coal.CollisionGeometry, pin.SE3]]:
    """The stand-in primitives of one link and their placements in the link frame (rule in
    the module doc). ``children``: child-joint positions [m]; ``inertia``: 3x3 about the COM
    in the link frame [kg·m²] or None."""
    out = []
    for p in children:
        length = float(np.linalg.norm(p))
        if length < 1e-6:
            continue
        radius = max(0.01, 0.08 * length)
        out.append((coal.Capsule(radius, length), pin.SE3(_rotation_z_to(p / length), p / 2)))
    if out:
        return out
    if mass and mass > 0 and inertia is not None:
        lam, axes = np.linalg.eigh(np.asarray(inertia, float))
        sq = 6.0 * (lam.sum() - 2.0 * lam) / mass
        sides = np.clip(np.sqrt(np.maximum(sq, 0.0)), 0.01, 1.0)
        if np.linalg.det(axes) < 0:
            axes[:, 0] *= -1.0
        return [(coal.Box(*sides), pin.SE3(axes, np.asarray(com, float)))]
    return [(coal.Sphere(0.02), pin.SE3.Identity())]


def visual_geometry(
    full: pin.Model,
    raw: bytes,
    report,
    unusable: Mapping[str, str],
) -> tuple[pin.GeometryModel, tuple[Replacement, ...]]:
    """Visual geometry of ``full`` from the validated URDF ``raw``; stand-ins where needed.

    Meshes are drawn from the bytes the validation read and checked
    (:func:`rbctrl.urdf_safety.geometry.build_visual_model`), never re-read from their paths.

    Args:
        full: Pinocchio model built from ``raw`` (not reduced).
        raw: The validated URDF bytes.
        report: The validation report (its ``meshes`` hold the checked mesh bytes).
        unusable: mesh filename → why it cannot be used (missing, LFS pointer, refused).

    Returns:
        The geometry model (checked meshes, plus stand-ins) and the replacements made.
    """
    from rbctrl.urdf_safety.geometry import build_visual_model

    root = ET.fromstring(raw)  # already validated by rbctrl.urdf_safety (no DTD, no entity)
    names = dict.fromkeys(m.get("filename") for m in root.iter("mesh"))
    if all(n in report.meshes and n not in unusable for n in names):
        # Every mesh checked: one build loads each once. The probe below runs the same mesh
        # loader on the same bytes, so it refuses a mesh only if this build fails too.
        try:
            return build_visual_model(full, ET.tostring(root), report), ()
        except Exception:  # noqa: BLE001 - a mesh the loader refuses: found one by one below
            pass
    loader = coal.MeshLoader()
    reasons = dict(unusable)
    with tempfile.TemporaryDirectory(prefix="rbctrl-mesh-check-") as tmp:
        for name in names:
            checked = report.meshes.get(name)
            if checked is None or name in reasons:
                reasons.setdefault(name, f"mesh filename {name!r}: not readable")
                continue
            try:  # the mesh loader's own verdict on the checked bytes (assimp may raise)
                probe = os.path.join(tmp, f"probe{checked.suffix}")
                with open(probe, "wb") as fh:
                    fh.write(checked.data)
                loader.load(probe, np.ones(3))
            except Exception as exc:  # noqa: BLE001 - any loader failure means "unusable"
                first = str(exc).strip().splitlines()[0] if str(exc).strip() else "failed"
                reasons[name] = f"mesh filename {name!r}: the mesh loader refused it ({first})"
    replaced: list[Replacement] = []
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            mesh = visual.find("geometry/mesh")
            if mesh is not None and mesh.get("filename") in reasons:
                link.remove(visual)
                name = mesh.get("filename")
                replaced.append(Replacement(link.get("name"), name, reasons[name]))
    try:
        geom = build_visual_model(full, ET.tostring(root), report)
    except Exception as exc:  # noqa: BLE001 - geometry never blocks: draw stand-ins only
        first = (str(exc).strip().splitlines() or ["failed"])[0]
        for link in root.findall("link"):
            for visual in link.findall("visual"):
                mesh = visual.find("geometry/mesh")
                link.remove(visual)
                if mesh is not None:
                    why = f"mesh filename {mesh.get('filename')!r}: Pinocchio refused it ({first})"
                    replaced.append(Replacement(link.get("name"), mesh.get("filename"), why))
        geom = build_visual_model(full, ET.tostring(root), report)
    _add_standins(full, geom, root, {r.link for r in replaced})
    return geom, tuple(replaced)


def _add_standins(full: pin.Model, geom: pin.GeometryModel, root: ET.Element, links) -> None:
    children: dict[str, list[np.ndarray]] = {}
    for joint in root.findall("joint"):
        parent = joint.find("parent").get("link")
        origin = joint.find("origin")
        xyz = [0.0, 0.0, 0.0] if origin is None else origin.get("xyz", "0 0 0").split()
        children.setdefault(parent, []).append(np.array([float(x) for x in xyz]))
    for link in root.findall("link"):
        name = link.get("name")
        if name not in links or not full.existFrame(name, pin.FrameType.BODY):
            continue
        fid = full.getFrameId(name, pin.FrameType.BODY)
        frame = full.frames[fid]
        mass, com, inertia = _inertial(link)
        for k, (shape, placement) in enumerate(
            standin_shapes(children.get(name, []), mass, com, inertia)
        ):
            obj = pin.GeometryObject(f"{STANDIN_PREFIX}{name}:{k}", frame.parentJoint, fid,
                                     frame.placement * placement, shape)  # fmt: skip
            obj.meshColor = _GREY
            geom.addGeometryObject(obj)


def _inertial(link: ET.Element):
    inertial = link.find("inertial")
    if inertial is None or inertial.find("mass") is None or inertial.find("inertia") is None:
        return None, None, None
    mass = float(inertial.find("mass").get("value"))
    origin = inertial.find("origin")
    xyz = np.array([float(x) for x in (origin.get("xyz", "0 0 0") if origin is not None
                                       else "0 0 0").split()])  # fmt: skip
    rpy = [float(x) for x in (origin.get("rpy", "0 0 0") if origin is not None
                              else "0 0 0").split()]  # fmt: skip
    i = {k: float(inertial.find("inertia").get(k)) for k in
         ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}  # fmt: skip
    J = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]],
                  [i["ixz"], i["iyz"], i["izz"]]])  # fmt: skip
    R = pin.rpy.rpyToMatrix(*rpy)
    return mass, xyz, R @ J @ R.T
