"""Tests of rbctrl.core.progress: the stderr progress bar."""

from __future__ import annotations

import io

from rbctrl.core.progress import Progress


def test_bar_ends_with_a_newline_and_can_be_silenced():
    """The bar prints done/total and a final newline; a disabled bar prints nothing."""
    out = io.StringIO()
    bar = Progress("work", stream=out)
    for k in range(1, 6):
        bar(k, 5)
    last = out.getvalue().split("\r")[-1]
    assert "5/5" in last and "#" * 30 in last
    assert out.getvalue().endswith("\n") and "work" in out.getvalue()
    quiet = io.StringIO()
    Progress("work", enabled=False, stream=quiet)(5, 5)
    assert quiet.getvalue() == ""
