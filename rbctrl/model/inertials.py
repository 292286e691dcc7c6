"""Per-link dynamic parameters, read from a (validated) URDF.

Pinocchio merges every link fixed to a joint's body into one inertia. Each URDF link still
contributes its own dynamic-parameter vector to that body, expressed in the joint frame:

.. math:: π_{body} = \\sum_{l \\in body} π_l,
   \\quad π = [m, m c_x, m c_y, m c_z, I_{xx}, I_{xy}, I_{yy}, I_{xz}, I_{yz}, I_{zz}]

(Pinocchio's ``Inertia.toDynamicParameters`` order, inertia about the joint origin), so
scaling one link's mass at a fixed COM scales its π_l, and the joint torques stay linear in
the per-link parameters through the joint-torque regressor.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import defusedxml.ElementTree as ET
import numpy as np
import pinocchio as pin

from rbctrl.errors import ModelError

__all__ = ["LinkParameters", "link_parameters"]


@dataclass(frozen=True)
class LinkParameters:
    """Dynamic parameters of one URDF link, in the frame of the joint that carries it.

    Attributes:
        link: URDF link name.
        joint: Index of the Pinocchio joint whose body the link belongs to (≥ 1).
        pi: Dynamic parameters π_l, shape (10,), about the joint origin.
    """

    link: str
    joint: int
    pi: np.ndarray

    @property
    def mass(self) -> float:
        """Mass of the link [kg]."""
        return float(self.pi[0])


def _floats(text: str | None, count: int, default: float = 0.0) -> np.ndarray:
    if text is None:
        return np.full(count, default)
    return np.array([float(x) for x in text.split()], dtype=float)


def _inertia_in_link(inertial) -> pin.Inertia:
    """The ``<inertial>`` element as a Pinocchio inertia in the link frame."""
    origin = inertial.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, 3)
    rpy = _floats(origin.get("rpy") if origin is not None else None, 3)
    mass = float(inertial.find("mass").get("value"))
    el = inertial.find("inertia")
    get = (lambda k: float(el.get(k, 0.0))) if el is not None else (lambda k: 0.0)
    inertia_com = np.array(
        [
            [get("ixx"), get("ixy"), get("ixz")],
            [get("ixy"), get("iyy"), get("iyz")],
            [get("ixz"), get("iyz"), get("izz")],
        ]
    )
    rot = pin.rpy.rpyToMatrix(*rpy)
    # Inertia about the COM expressed in the link frame: R I Rᵀ.
    return pin.Inertia(mass, xyz, rot @ inertia_com @ rot.T)


def link_parameters(model: pin.Model, urdf: Path | bytes) -> tuple[LinkParameters, ...]:
    """Per-link dynamic parameters π_l of every massive link carried by a moving joint.

    Args:
        model: Pinocchio model built from ``urdf_path`` (possibly reduced).
        urdf: The validated URDF, as a path or as its bytes.

    Returns:
        One entry per massive link attached to a joint ≥ 1, in Pinocchio frame order.

    Raises:
        ModelError: The sum of the link parameters of a body does not reproduce Pinocchio's
            body inertia (a URDF construct rbctrl does not understand).
    """
    root = ET.fromstring(urdf) if isinstance(urdf, bytes) else ET.parse(str(urdf)).getroot()
    inertials = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is not None and inertial.find("mass") is not None:
            inertials[link.get("name")] = _inertia_in_link(inertial)
    out = []
    total = [np.zeros(10) for _ in range(model.njoints)]
    for frame in model.frames:
        if frame.type != pin.FrameType.BODY or frame.name not in inertials:
            continue
        inertia = frame.placement.act(inertials[frame.name])
        pi = np.asarray(inertia.toDynamicParameters(), dtype=float).copy()
        total[frame.parentJoint] += pi
        if frame.parentJoint > 0 and pi[0] > 0.0:
            out.append(LinkParameters(link=frame.name, joint=int(frame.parentJoint), pi=pi))
    for j in range(1, model.njoints):
        ref = np.asarray(model.inertias[j].toDynamicParameters())
        if not np.allclose(total[j], ref, rtol=1e-9, atol=1e-12):
            raise ModelError(
                f"link inertias of joint {model.names[j]!r} do not sum to Pinocchio's body "
                f"inertia (|Δπ| = {np.abs(total[j] - ref).max():.3g})",
                element=model.names[j],
                value=total[j].tolist(),
            )
    return tuple(out)
