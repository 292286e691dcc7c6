"""Tests of rbctrl.threads: thread pools run one thread inside the call, restored after."""

from __future__ import annotations

import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from rbctrl.core.threads import single_blas_thread


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info()]


def test_one_thread_inside_and_restored_after():
    """Every BLAS and OpenMP pool runs one thread inside the call and its old size after it."""
    if not _blas_threads():
        pytest.skip("no thread pool loaded")
    with threadpool_limits(limits=2):
        before = _blas_threads()
        inside = single_blas_thread(_blas_threads)()
        after = _blas_threads()
    assert inside == [1] * len(before)
    assert after == before


def test_restored_when_the_call_raises():
    """The previous limits come back when the decorated call raises."""

    @single_blas_thread
    def boom():
        raise RuntimeError("x")

    with threadpool_limits(limits=2):
        before = _blas_threads()
        with pytest.raises(RuntimeError):
            boom()
        assert _blas_threads() == before


def test_wraps_keeps_name_and_doc():
    """The decorated function keeps its name, its docstring and its unpinned original."""

    def f():
        """doc"""
        return 3

    g = single_blas_thread(f)
    assert g.__name__ == "f" and g.__doc__ == "doc" and g.__wrapped__ is f and g() == 3
