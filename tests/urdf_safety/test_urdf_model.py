"""Tests of rbctrl.urdf_safety.urdf_model: yourdfpy on validated bytes; why the checks go first."""

import numpy as np
import pinocchio as pin
import pytest

from rbctrl.errors import UrdfStructureError, UrdfValueError, UrdfXmlError
from rbctrl.model.catalogue import EXAMPLE_ROBOTS, locate_robot
from rbctrl.model.robot import Robot
from rbctrl.urdf_safety.checks import validate_urdf
from rbctrl.urdf_safety.urdf_model import parse_urdf_model, urdf_model_bytes

_INERTIA = '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>'


def _urdf(inertial: str, dynamics: str = '<dynamics damping="0.1"/>', visual: str = "") -> bytes:
    return (
        '<robot name="r"><link name="a"/><link name="b">'
        f"<inertial>{inertial}</inertial>{visual}</link>"
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
        f"{dynamics}</joint></robot>"
    ).encode()


@pytest.mark.parametrize(
    ("raw", "seen", "error"),
    [
        (_urdf('<mass value="1_0"/>' + _INERTIA), lambda m: m.link_map["b"].inertial.mass == 10.0,
         UrdfValueError),
        (_urdf('<mass value="nan"/>' + _INERTIA),
         lambda m: np.isnan(m.link_map["b"].inertial.mass), UrdfValueError),
        (_urdf('<mass value="1"/><mass value="2"/>' + _INERTIA),
         lambda m: m.link_map["b"].inertial.mass == 1.0, UrdfStructureError),
        (_urdf('<mass value="1"/><inertia iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>'),
         lambda m: m.link_map["b"].inertial.inertia[0, 0] == 1.0, UrdfValueError),
        (_urdf('<mass value="1"/>' + _INERTIA, '<dynamics damping="abc"/>'),
         lambda m: m.joint_map["j"].dynamics.damping == "abc", UrdfValueError),
    ],
)  # fmt: skip
def test_yourdfpy_normalises_what_the_checks_refuse(tmp_path, raw, seen, error):
    """yourdfpy accepts each defect with a normalised value; validate_urdf refuses it."""
    assert seen(parse_urdf_model(raw))
    path = tmp_path / "r.urdf"
    path.write_bytes(raw)
    with pytest.raises(error):
        validate_urdf(path)


def test_meshes_are_never_opened_and_round_trip():
    """A mesh path that does not exist parses (nothing is opened) and is written verbatim."""
    mesh = "package://nowhere/meshes/missing.stl"
    visual = f'<visual><geometry><mesh filename="{mesh}"/></geometry></visual>'
    model = parse_urdf_model(_urdf('<mass value="1"/>' + _INERTIA, visual=visual))
    assert model.link_map["b"].visuals[0].geometry.mesh.filename == mesh
    again = parse_urdf_model(urdf_model_bytes(model))
    assert again.link_map["b"].visuals[0].geometry.mesh.filename == mesh
    assert again.link_map["b"].inertial.mass == 1.0


def test_dtd_is_refused():
    """Bytes with a DTD (an entity) are refused before yourdfpy sees them."""
    raw = b'<!DOCTYPE r [<!ENTITY e "1">]>' + _urdf('<mass value="&e;"/>' + _INERTIA)
    with pytest.raises(UrdfXmlError):
        parse_urdf_model(raw)


def test_write_read_is_exact(ur5, tmp_path):
    """UR5 written by yourdfpy and loaded again by rbctrl has the same link parameters
    and M(q) to 1e-12."""
    path = tmp_path / "ur5.urdf"
    path.write_bytes(urdf_model_bytes(parse_urdf_model(ur5.urdf_path.read_bytes())))
    back = Robot.from_urdf(path, package_dirs=ur5.package_dirs, tip=ur5.tip)
    for a, b in zip(ur5.links, back.links):
        assert a.link == b.link
        np.testing.assert_allclose(a.pi, b.pi, rtol=0, atol=1e-12)
    q = ur5.random_configuration(np.random.default_rng(0))
    np.testing.assert_allclose(back.mass_matrix(q), ur5.mass_matrix(q), rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["rr_planar", *sorted(EXAMPLE_ROBOTS)])
def test_validator_and_yourdfpy_read_the_same_robot(name):
    """The strict ElementTree walk and yourdfpy's model agree on every joint (type, links,
    origin, axis, limits, dynamics) and every link (mass, COM, inertia, mesh URIs)."""
    src = locate_robot(name)
    report = validate_urdf(src.urdf, package_dirs=src.package_dirs)
    model = parse_urdf_model(src.urdf.read_bytes())
    assert [j.name for j in report.joints] == [j.name for j in model.robot.joints]
    for info, j in zip(report.joints, model.robot.joints):
        assert (info.type, info.parent, info.child) == (j.type, j.parent, j.child)
        origin = np.eye(4) if j.origin is None else j.origin
        want = np.eye(4)
        want[:3, :3], want[:3, 3] = pin.rpy.rpyToMatrix(*info.origin_rpy), info.origin_xyz
        np.testing.assert_allclose(origin, want, atol=1e-12)
        if j.axis is not None:
            np.testing.assert_allclose(j.axis, info.axis, atol=0)
        lim = j.limit
        if lim is not None:
            assert (lim.effort, lim.velocity) == (info.effort, info.velocity)
        if info.type in ("revolute", "prismatic"):
            assert (lim.lower, lim.upper) == (info.lower, info.upper)
        dyn = j.dynamics
        assert float(getattr(dyn, "damping", None) or 0.0) == info.damping
        assert float(getattr(dyn, "friction", None) or 0.0) == info.friction
    assert [li.name for li in report.links] == [lk.name for lk in model.robot.links]
    for info, link in zip(report.links, model.robot.links):
        inertial = link.inertial
        assert (inertial is None) == (info.mass is None)
        if inertial is not None:
            assert inertial.mass == info.mass
            np.testing.assert_allclose(inertial.origin[:3, 3], info.com, atol=0)
            ixx, ixy, ixz, iyy, iyz, izz = info.inertia
            full = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
            np.testing.assert_array_equal(inertial.inertia, full)
        uris = [g.geometry.mesh.filename for g in link.visuals + link.collisions
                if g.geometry.mesh is not None]  # fmt: skip
        assert len(dict.fromkeys(uris)) == len(info.mesh_files)
