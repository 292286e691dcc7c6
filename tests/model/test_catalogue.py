"""Tests of rbctrl.model.catalogue: locating the bundled arm and example-robot-data's arms."""

from __future__ import annotations

import pytest

from rbctrl.errors import ModelError
from rbctrl.model.catalogue import EXAMPLE_ROBOTS, example_robot_data_share, locate_robot


def test_bundled_arm_has_its_uncertainty_file():
    """rr_planar resolves to the bundled URDF with Table 1 beside it."""
    src = locate_robot("rr_planar")
    assert src.urdf.name == "rr_planar.urdf" and src.urdf.is_file()
    assert src.uncertainty is not None and src.uncertainty.name == "rr_planar.uncertainty.toml"


def test_every_example_robot_exists():
    """Every listed example-robot-data arm has its URDF inside the share folder."""
    share = example_robot_data_share()
    assert (share / "example-robot-data" / "robots").is_dir()
    for name in EXAMPLE_ROBOTS:
        src = locate_robot(name)
        assert src.urdf.is_file() and src.package_dirs == (share,)


def test_paths_and_unknown_names(tmp_path):
    """A path is taken as a URDF (package dirs left to inference); an unknown name lists
    the known ones."""
    src = locate_robot(tmp_path / "arm.urdf")
    assert src.name == "arm" and src.package_dirs == ()
    with pytest.raises(ModelError, match="panda"):
        locate_robot("nonsense")
