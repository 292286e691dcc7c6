"""Every declared dependency is used by the package, the tests or the docs, and the docs say why."""

from __future__ import annotations

import re
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]

#: How each distribution shows up in the sources (an import, or its metadata name).
USE = {
    "pin": r"import pinocchio",
    "example-robot-data": r'distribution\("example-robot-data"\)',
    "yourdfpy": r"import yourdfpy",
    "numpy": r"import numpy",
    "scipy": r"from scipy",
    "cvxpy": r"import cvxpy",
    "clarabel": r"import clarabel",
    "scs": r"import scs",
    "meshcat": r"import meshcat",
    "matplotlib": r"from matplotlib",
    "defusedxml": r"import defusedxml",
    "xacro": r"import xacro",
    "u-msgpack-python": r"import umsgpack",
    "tqdm": r"from tqdm",
    "threadpoolctl": r"from threadpoolctl",
    "tomli": r"import tomli",
    "pytest": r"import pytest",
    "hypothesis": r"from hypothesis|import hypothesis",
    "control": r"import control",
    "slycot": r"hinfsyn",  # python-control's hinfsyn runs SLICOT through slycot
    "nbclient": r'importorskip\("nbclient"\)',
    "nbformat": r'importorskip\("nbformat"\)',
    "ipykernel": r'importorskip\("ipykernel"\)',
    "distributed": r'importorskip\("distributed"\)|import distributed',
    "docutils": r'importorskip\("docutils.core"\)',
    "ruff": None,  # the linter: run, not imported
    "sphinx": r"sphinx\.ext\.autodoc",  # the docs builder, configured in docs/conf.py
    "myst-nb": r'"myst_nb"',
}


def _declared() -> set[str]:
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    specs = list(meta["dependencies"])
    for extra in meta.get("optional-dependencies", {}).values():
        specs += extra
    return {re.match(r"[A-Za-z0-9_.-]+", s).group(0).lower() for s in specs}


def test_every_dependency_is_used():
    """Each declared distribution is imported (or located) somewhere in rbctrl/, tests/ or docs/."""
    sources = "\n".join(
        p.read_text(encoding="utf-8")
        for d in ("rbctrl", "tests", "docs")
        for p in (ROOT / d).rglob("*.py")
        if p.name != "test_dependencies.py"
    )
    declared = _declared()
    assert declared <= set(USE), f"add a use for {sorted(declared - set(USE))}"
    unused = [d for d in declared if USE[d] is not None and not re.search(USE[d], sources)]
    assert not unused


def test_dependencies_page_lists_exactly_the_declared_packages():
    """The Dependencies page's table names every declared distribution and no other."""
    text = (ROOT / "docs" / "dependencies.md").read_text(encoding="utf-8")
    section = text.split("# Dependencies", 1)[1]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "---" not in line]
    named = {
        name.lower() for row in rows[1:] for name in re.findall(r"`([^`]+)`", row.split("|")[1])
    }
    assert _declared() <= named
    assert named - _declared() <= {"dask"}  # named as what distributed brings
