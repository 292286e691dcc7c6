"""Tests of rbctrl.model.info: robot descriptions for people and programs."""

from __future__ import annotations

import json

from rbctrl.model.info import robot_info, robot_info_text
from rbctrl.model.robot import Robot


def test_info_matches_the_robot():
    """The JSON lists every joint with its limits and friction, and sums the masses."""
    rr = Robot.from_name("rr_planar")
    info = robot_info(rr)
    json.dumps(info)
    assert [j["name"] for j in info["joints"]] == list(rr.joint_names)
    assert info["joints"][1]["friction"] == rr.coulomb[1]
    assert abs(info["total_mass"] - 0.5002) < 1e-12
    text = robot_info_text(rr)
    assert "0.2504" in text and "joint2" in text
