"""Per-link dynamic parameters, read from a (validated) URDF's ``<inertial>`` elements.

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

import numpy as np
import pinocchio as pin

from rbctrl.errors import ModelError
from rbctrl.urdf_safety.inertials import LinkInertial, read_inertials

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


def _inertia_in_link(inertial: LinkInertial) -> pin.Inertia:
    """A link's ``<inertial>`` (pose R, t of the inertial frame, mass, inertia about the COM
    in the inertial frame) as a Pinocchio inertia in the link frame."""
    rot, xyz, inertia_com = inertial.rotation, inertial.com, inertial.inertia
    # Inertia about the COM expressed in the link frame, R I Rᵀ, shifted to the link origin:
    # I_o = I_c + m (|c|² 1 − c cᵀ). Built from π (pin.Inertia's constructor refuses an
    # indefinite I_c, which a locked link may have when its composite body is physical).
    m = float(inertial.mass)
    if m <= 0.0:  # massless: π would divide by m; its I_c is zero unless welded to the world
        return pin.Inertia(0.0, xyz, rot @ inertia_com @ rot.T)
    i_o = rot @ inertia_com @ rot.T + m * (xyz @ xyz * np.eye(3) - np.outer(xyz, xyz))
    pi = [m, *(m * xyz), i_o[0, 0], i_o[0, 1], i_o[1, 1], i_o[0, 2], i_o[1, 2], i_o[2, 2]]
    return pin.Inertia.FromDynamicParameters(np.array(pi))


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
    from rbctrl.urdf_safety.paths import read_untrusted_file

    raw = urdf if isinstance(urdf, bytes) else read_untrusted_file(urdf)
    inertials = {name: _inertia_in_link(i) for name, i in read_inertials(raw).items()}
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
