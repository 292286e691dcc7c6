"""The package root: an explicit, sorted __all__ whose every name resolves."""

from __future__ import annotations

import rbctrl
from rbctrl._version import __version__


def test_all_is_sorted_and_resolves():
    """rbctrl.__all__ is sorted, has no duplicates and names only attributes that exist."""
    names = list(rbctrl.__all__)
    assert names == sorted(set(names))
    assert [n for n in names if not hasattr(rbctrl, n)] == []


def test_version_comes_from_version_module():
    """rbctrl.__version__ is the one in rbctrl._version (what pyproject reads)."""
    assert rbctrl.__version__ == __version__
