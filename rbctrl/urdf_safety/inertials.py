"""The ``<inertial>`` of every link of a URDF whose bytes rbctrl has already validated.

:func:`rbctrl.urdf_safety.checks.validate_urdf` has checked each ``<inertial>`` (one
``<mass value>``, one ``<inertia>`` with its six entries, an optional ``<origin>``, every
number finite); :func:`read_inertials` reads the same elements again from the same bytes
with the same number readers. The pose of the inertial frame in the link frame is the URDF's

.. math:: R = R_z(y)\\, R_y(p)\\, R_x(r), \\qquad t = (x, y, z) [m]

(roll–pitch–yaw about the fixed axes x, y, z), written out entry by entry as yourdfpy /
trimesh's ``euler_matrix`` computes it (same products in the same order, so each entry is
the same float; ``tests/urdf_safety/test_inertials.py`` compares the two). This reader
spares every robot load the ~0.5 s import of yourdfpy and trimesh.
"""

from __future__ import annotations

from dataclasses import dataclass

import defusedxml.ElementTree as DET
import numpy as np

from rbctrl.errors import UrdfValueError, UrdfXmlError
from rbctrl.urdf_safety.values import number_attr, vector_attr

__all__ = ["LinkInertial", "read_inertials", "rpy_matrix"]

_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


@dataclass(frozen=True)
class LinkInertial:
    """One link's ``<inertial>``.

    Attributes:
        mass: m [kg].
        rotation: R of the inertial frame in the link frame, shape (3, 3) (identity without
            ``<origin>``).
        com: t, the centre of mass in the link frame, shape (3,) [m].
        inertia: I_c about the COM in the inertial frame, symmetric (3, 3) [kg·m²].
    """

    mass: float
    rotation: np.ndarray
    com: np.ndarray
    inertia: np.ndarray


def rpy_matrix(rpy) -> np.ndarray:
    """R = R_z(y) R_y(p) R_x(r) of the URDF angles ``rpy`` = (r, p, y) [rad], shape (3, 3)."""
    r, p, y = (np.float64(a) for a in rpy)
    sr, sp, sy = np.sin(r), np.sin(p), np.sin(y)
    cr, cp, cy = np.cos(r), np.cos(p), np.cos(y)
    return np.array(
        [
            [cp * cy, sp * (sr * cy) - cr * sy, sp * (cr * cy) + sr * sy],
            [cp * sy, sp * (sr * sy) + cr * cy, sp * (cr * sy) - sr * cy],
            [-sp, cp * sr, cp * cr],
        ]
    )


def read_inertials(raw: bytes) -> dict[str, LinkInertial]:
    """Link name → its inertial, for every ``<link>`` of validated URDF bytes that has an
    ``<inertial>`` with a ``<mass>`` (document order).

    Raises:
        UrdfXmlError: The bytes are not strict XML without DTD or entities.
        UrdfValueError: A number is missing or not finite (the validator refuses such bytes).
    """
    try:
        root = DET.fromstring(raw, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except Exception as exc:  # ParseError or a defusedxml refusal
        raise UrdfXmlError(f"URDF bytes are not strict XML: {exc}", value=len(raw)) from exc
    out: dict[str, LinkInertial] = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        mass_elem = None if inertial is None else inertial.find("mass")
        if mass_elem is None:
            continue
        where = f"link '{link.get('name')}' <inertial>"
        origin = inertial.find("origin")
        zero = (0.0, 0.0, 0.0)
        xyz = vector_attr(origin, "xyz", f"{where} <origin>", default=zero)
        rpy = vector_attr(origin, "rpy", f"{where} <origin>", default=zero)
        inertia = inertial.find("inertia")
        if inertia is None:
            raise UrdfValueError(f"{where}: no <inertia>", element=where)
        ixx, ixy, ixz, iyy, iyz, izz = (
            number_attr(inertia, key, f"{where} <inertia>") for key in _INERTIA_KEYS
        )
        out[link.get("name")] = LinkInertial(
            mass=number_attr(mass_elem, "value", f"{where} <mass>"),
            rotation=np.eye(3) if origin is None else rpy_matrix(rpy),
            com=np.array(xyz, dtype=float),
            inertia=np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float),
        )
    return out
