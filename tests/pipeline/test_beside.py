"""Tests of rbctrl.pipeline._beside: one call in a forked second process."""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest

from rbctrl.errors import InvalidInputError
from rbctrl.pipeline._beside import beside


def test_the_answer_comes_from_a_second_process_and_equals_the_call():
    """With fork on ≥ 2 cores the call runs in another process, and its answer (arrays
    included) is the one the same call gives in the caller."""

    def work():
        rng = np.random.default_rng(5)
        return os.getpid(), np.linalg.eigvalsh(rng.standard_normal((6, 6)) + np.eye(6) * 9)

    job = beside(work)
    pid, got = job.result()
    assert np.array_equal(got, work()[1])
    if job.forked:
        assert pid != os.getpid()


def test_a_call_beside_inside_a_child_runs_in_that_child():
    """A child of beside is daemonic and may have no children: work it puts beside itself
    runs in the child (same process id), with the answer the caller would get."""

    def inner():
        return os.getpid()

    def outer():
        job = beside(inner)
        return os.getpid(), job.forked, job.result()

    pid, forked, inner_pid = beside(outer).result()
    assert inner_pid == pid and not forked


def test_errors_and_warnings_of_the_call_reach_the_caller():
    """An exception of the call is raised by result(), and its warnings are raised again
    in the caller."""

    def fails():
        raise InvalidInputError("bad request", value=3)

    with pytest.raises(InvalidInputError, match="bad request"):
        beside(fails).result()

    def warns():
        warnings.warn("loose answer", RuntimeWarning, stacklevel=1)
        return 1

    with pytest.warns(RuntimeWarning, match="loose answer"):
        assert beside(warns).result() == 1


@pytest.mark.parametrize("fork", [True, False])
def test_a_fed_call_starts_on_its_own_and_gets_the_value_fed_later(monkeypatch, fork):
    """A fed call does its own part first and then gets what the caller feeds it, forked or
    run in the caller, with the answer of the same call in one process."""
    import rbctrl.pipeline._beside as mod

    if not fork:
        monkeypatch.setattr(mod, "_can_fork", lambda: False)

    def work(get):
        rng = np.random.default_rng(2)
        pts = rng.standard_normal((500, 3))  # made before the value exists
        centre = get()
        return float((np.linalg.norm(pts - centre, axis=1) < 1.0).mean())

    job = mod.beside_fed(work)
    centre = np.array([0.2, -0.1, 0.3])
    job.feed(centre)
    got = job.result()
    assert got == work(lambda: centre)
    assert 0.0 < got < 1.0
    assert job.forked == (fork and mod._can_fork())
