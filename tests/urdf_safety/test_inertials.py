"""Tests of rbctrl.urdf_safety.inertials: the links' <inertial> read from validated bytes."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import UrdfXmlError
from rbctrl.model.catalogue import BUNDLED_ROBOTS, EXAMPLE_ROBOTS, locate_robot
from rbctrl.urdf_safety.inertials import read_inertials, rpy_matrix
from rbctrl.urdf_safety.urdf_model import parse_urdf_model


def _same_as_yourdfpy(raw: bytes) -> None:
    """read_inertials(raw) holds the links, masses, poses and inertias yourdfpy reads, each
    float identical."""
    ours = read_inertials(raw)
    theirs = {
        link.name: link.inertial
        for link in parse_urdf_model(raw).robot.links
        if link.inertial is not None and link.inertial.mass is not None
    }
    assert list(ours) == list(theirs)
    for name, mine in ours.items():
        ref = theirs[name]
        origin = np.eye(4) if ref.origin is None else np.asarray(ref.origin, dtype=float)
        assert mine.mass == ref.mass
        assert np.array_equal(mine.rotation, origin[:3, :3]), name
        assert np.array_equal(mine.com, origin[:3, 3]), name
        assert np.array_equal(mine.inertia, np.asarray(ref.inertia, dtype=float)), name


@pytest.mark.parametrize("name", [*BUNDLED_ROBOTS, *EXAMPLE_ROBOTS])
def test_catalogue_matches_yourdfpy(name):
    """On every catalogue robot the inertials equal yourdfpy's, float for float."""
    _same_as_yourdfpy(locate_robot(name).urdf.read_bytes())


def _urdf(rng: np.random.Generator, links: int) -> bytes:
    body = []
    for k in range(links):
        xyz = " ".join(repr(float(x)) for x in rng.normal(size=3))
        rpy = " ".join(repr(float(x)) for x in rng.uniform(-4, 4, size=3))
        i = [float(x) for x in rng.uniform(0.01, 1, size=6)]
        origin = f'<origin xyz="{xyz}" rpy="{rpy}"/>' if k % 3 else ""  # some without
        body.append(
            f'<link name="l{k}"><inertial>{origin}<mass value="{float(rng.uniform(0.1, 5))!r}"/>'
            f'<inertia ixx="{i[0]!r}" ixy="{i[1]!r}" ixz="{i[2]!r}" iyy="{i[3]!r}" '
            f'iyz="{i[4]!r}" izz="{i[5]!r}"/></inertial></link>'
        )
    body.append('<link name="bare"/>')
    return f'<robot name="r">{"".join(body)}</robot>'.encode()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_poses_match_yourdfpy(seed):
    """On links with random origins (rpy in [−4, 4] rad) the poses equal yourdfpy's bit for
    bit, and a link without <inertial> is left out."""
    raw = _urdf(np.random.default_rng(seed), 40)
    _same_as_yourdfpy(raw)
    assert "bare" not in read_inertials(raw)


def test_rpy_is_rz_ry_rx():
    """rpy_matrix(r, p, y) = R_z(y) R_y(p) R_x(r), a rotation (to 1e-15)."""
    r, p, y = 0.3, -1.1, 2.5

    def rot(axis, a):
        c, s = np.cos(a), np.sin(a)
        i, j = [k for k in range(3) if k != axis]
        m = np.eye(3)
        m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        return m if axis != 1 else m.T  # R_y has the sine's signs swapped

    R = rpy_matrix((r, p, y))
    np.testing.assert_allclose(R, rot(2, y) @ rot(1, p) @ rot(0, r), atol=1e-15)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)


def test_not_xml_refused():
    """Bytes with a DTD are refused with UrdfXmlError."""
    with pytest.raises(UrdfXmlError):
        read_inertials(b'<!DOCTYPE r [<!ENTITY e "x">]><robot name="r">&e;</robot>')
