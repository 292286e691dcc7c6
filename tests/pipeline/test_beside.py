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
