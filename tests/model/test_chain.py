"""Tests of rbctrl.model.chain: reduction to the controlled serial chain."""

from __future__ import annotations

import pinocchio as pin
import pytest

from rbctrl.errors import ModelError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.chain import frame_index, reduce_to_chain


@pytest.fixture(scope="module")
def panda_full():
    return pin.buildModelFromUrdf(str(locate_robot("panda").urdf))


def test_fingers_locked_by_default(panda_full):
    """Panda's two finger joints are locked and the tip is the hand's TCP frame."""
    reduced, tip = reduce_to_chain(panda_full)
    assert panda_full.nv == 9 and reduced.nv == 7
    assert tip == "panda_hand_tcp"


def test_explicit_locks_and_tip(panda_full):
    """Explicit locked joints replace the default; a tip keeps only its supporting chain."""
    reduced, _ = reduce_to_chain(panda_full, locked_joints=["panda_joint7"], tip="panda_link6")
    assert list(reduced.names)[1:] == [f"panda_joint{i}" for i in range(1, 7)]


def test_unknown_names_listed(panda_full):
    """Unknown joints to lock or an unknown tip raise ModelError listing candidates."""
    with pytest.raises(ModelError, match="panda_joint1"):
        reduce_to_chain(panda_full, locked_joints=["nope"])
    with pytest.raises(ModelError, match="candidates"):
        reduce_to_chain(panda_full, tip="nope")


def test_floating_base_refused():
    """A free-flyer root joint raises ModelError (fixed-base arms only)."""
    model = pin.buildModelFromUrdf(str(locate_robot("ur5").urdf), pin.JointModelFreeFlyer())
    with pytest.raises(ModelError, match="floating"):
        reduce_to_chain(model)


def test_frame_index_prefers_bodies():
    """A name shared by a joint frame and a body frame resolves to the body frame."""
    model = pin.Model()
    j = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "x")
    model.addJointFrame(j)
    model.addBodyFrame("x", j, pin.SE3.Identity(), -1)
    assert model.frames[frame_index(model, "x")].type == pin.FrameType.BODY
    with pytest.raises(ModelError):
        frame_index(model, "y")
