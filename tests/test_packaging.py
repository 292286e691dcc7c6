"""pyproject.toml ships every sub-package of rbctrl and the bundled robots."""

from __future__ import annotations

from pathlib import Path

import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]


def _setuptools() -> dict:
    path = REPO / "pyproject.toml"
    if not path.is_file():
        pytest.skip("not a source checkout")
    return tomllib.loads(path.read_text())["tool"]["setuptools"]


def test_every_subpackage_is_listed():
    """The packages list equals rbctrl's folders that hold an __init__.py, plus the data."""
    on_disk = {
        ".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "rbctrl").rglob("__init__.py")
    }
    assert set(_setuptools()["packages"]) == on_disk | {"rbctrl.bundled"}


def test_bundled_robots_are_mapped_to_urdf_folder():
    """rbctrl.bundled is the top-level urdf/ folder, and it holds the RR arm and its spec."""
    conf = _setuptools()
    assert conf["package-dir"]["rbctrl.bundled"] == "urdf"
    assert (REPO / "urdf" / "rr_planar.urdf").is_file()
    assert (REPO / "urdf" / "rr_planar.uncertainty.toml").is_file()
