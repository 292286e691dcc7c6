"""Tests of rbctrl.core.progress: tqdm bars, silent off a terminal unless asked."""

from __future__ import annotations

import io

from rbctrl.core.progress import Progress, progress_enabled


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_bar_counts_to_the_total_and_can_be_silenced():
    """An enabled bar prints its label and done/total and ends its line; a disabled one
    prints nothing."""
    out = io.StringIO()
    bar = Progress("work", enabled=True, stream=out)
    for k in range(1, 6):
        bar(k, 5)
    assert "work" in out.getvalue() and "5/5" in out.getvalue()
    assert out.getvalue().endswith("\n")
    quiet = io.StringIO()
    Progress("work", enabled=False, stream=quiet)(5, 5)
    assert quiet.getvalue() == ""


def test_default_follows_the_terminal():
    """``None`` shows a bar on a terminal and nothing on a plain stream; True/False win."""
    assert progress_enabled(None, _Tty()) and not progress_enabled(None, io.StringIO())
    assert progress_enabled(True, io.StringIO()) and not progress_enabled(False, _Tty())
    pipe = io.StringIO()
    Progress("work", stream=pipe)(3, 3)
    assert pipe.getvalue() == ""
    tty = _Tty()
    Progress("work", stream=tty)(3, 3)
    assert "3/3" in tty.getvalue()


def test_postfix_values_are_shown():
    """Keyword values given with a step appear on the bar."""
    out = io.StringIO()
    Progress("rounds", enabled=True, stream=out)(1, 1, gamma="5.37")
    assert "gamma=5.37" in out.getvalue()
