"""Tests of rbctrl.model.loader: a validated URDF reduced to its serial chain."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rbctrl.errors import UrdfError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.loader import load_urdf


def test_rr_arm_loads_as_two_joint_chain(rr):
    """The bundled RR URDF gives the 2-joint model, tip and link parameters Robot uses."""
    src = load_urdf(locate_robot("rr_planar").urdf)
    assert src.model.nv == 2 and src.tip == rr.tip
    assert [lp.link for lp in src.links] == [lp.link for lp in rr.links]
    assert np.allclose([lp.pi for lp in src.links], [lp.pi for lp in rr.links])
    with pytest.raises(dataclasses.FrozenInstanceError):
        src.tip = "other"


def test_invalid_urdf_is_refused_before_parsing(tmp_path):
    """A URDF with a negative mass is refused by validation, never parsed by Pinocchio."""
    text = locate_robot("rr_planar").urdf.read_text()
    bad = tmp_path / "bad.urdf"
    bad.write_text(text.replace('<mass value="', '<mass value="-', 1))
    with pytest.raises(UrdfError):
        load_urdf(bad)
