"""Shared fixtures: one quick demo run serves the demo and the browser tests."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def quick_demo(tmp_path_factory):
    """Folder written by ``rbctrl demo --quick`` and the command's exit status."""
    from rbctrl.cli import main

    out = tmp_path_factory.mktemp("demo") / "out"
    status = main(["demo", "--quick", "--out", str(out)])
    return out, status
