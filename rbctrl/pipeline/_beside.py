"""Run one call in a forked second process while the caller works on (private).

Parts of a design are independent of each other: the set's coverage (100 000 independent
draws) needs no K, so it runs beside the synthesis; the worst-case search and the λ bound
need K but not the fresh-plant check, so they run beside it. On Linux with two or more
cores :func:`beside` starts such a call in a child made by ``fork`` (which inherits the
robot, the spec and the synthesis result, so nothing but the answer is pickled) while the
caller goes on; the child makes the same deterministic calls as one process would, so the
answer is the same (its warnings are raised again in the caller, its exception too). Off
Linux, on one core, or when the child dies without an answer, the call runs in the caller.

A *fed* call (:func:`beside_fed`) is ``fn(get)``: it may start on what it has (e.g. the
coverage draws, which need no set) and ``get()`` waits for the value the caller hands it
later with :meth:`Beside.feed` (the calibrated set).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import warnings
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Generic, TypeVar

__all__ = ["Beside", "beside", "beside_fed"]

T = TypeVar("T")


def _child(fn: Callable[..., object], conn: Connection, fed: Connection | None = None) -> None:
    with warnings.catch_warnings(record=True) as caught:  # the caller's filters, recorded
        try:
            out: tuple = ("ok", fn() if fed is None else fn(fed.recv))
        except BaseException as exc:  # the caller re-raises or re-runs
            out = ("error", exc)
    found = [(str(w.message), w.category, w.filename, w.lineno) for w in caught]
    try:
        conn.send((*out, found))
    except Exception:
        conn.send(("error", None, found))
    finally:
        conn.close()


def _can_fork() -> bool:
    """Linux with ≥ 2 cores (macOS has fork, but forked children of some of its system
    libraries crash, which is why Python starts them by spawning there), outside a daemonic
    process (a child of :func:`beside` itself: it may have no children, so work it puts
    beside itself runs in it)."""
    return (
        sys.platform.startswith("linux")
        and "fork" in mp.get_all_start_methods()
        and (os.cpu_count() or 1) >= 2
        and not mp.current_process().daemon
    )


class Beside(Generic[T]):
    """Handle of :func:`beside`: :meth:`result` waits for the child (or runs ``fn``)."""

    def __init__(self, fn: Callable[..., T], fed: bool = False) -> None:
        self._fn = fn
        self._proc = None
        self._conn = None
        self._fed = fed
        self._feed: Connection | None = None
        self._value: list = []  # the fed value, for a call run in the caller
        if _can_fork():
            ctx = mp.get_context("fork")
            self._conn, send = ctx.Pipe(duplex=False)
            get = None
            if fed:
                get, self._feed = ctx.Pipe(duplex=False)
            self._proc = ctx.Process(target=_child, args=(fn, send, get), daemon=True)
            self._proc.start()
            send.close()
            if get is not None:
                get.close()

    def feed(self, value: object) -> None:
        """Hand ``value`` to a fed call (what its ``get()`` returns)."""
        self._value[:] = [value]
        if self._feed is not None:
            try:
                self._feed.send(value)
            except (BrokenPipeError, OSError):  # the child is gone: result() runs it here
                pass
            finally:
                self._feed.close()
                self._feed = None

    def _run_here(self) -> T:
        if not self._fed:
            return self._fn()
        return self._fn(lambda: self._value[0])

    @property
    def forked(self) -> bool:
        """Whether the call runs in a child process."""
        return self._proc is not None

    def cancel(self) -> None:
        """Stop the child (the caller no longer needs the answer)."""
        if self._proc is not None and self._proc.is_alive():
            self._proc.terminate()
        if self._feed is not None:
            self._feed.close()
            self._feed = None
        if self._proc is not None and self._conn is not None:
            self._proc.join()
            self._conn.close()

    def result(self) -> T:
        """The call's answer; an exception of the call is raised here."""
        if self._proc is None or self._conn is None:
            return self._run_here()
        try:
            kind, value, found = self._conn.recv()
        except (EOFError, OSError):  # the child died without an answer: run it here
            kind, value, found = "lost", None, []
        finally:
            self._conn.close()
            self._proc.join()
        for message, category, filename, lineno in found:  # the child's warnings, here
            warnings.warn_explicit(message, category, filename, lineno)
        if kind == "ok":
            return value
        if kind == "error" and value is not None:
            raise value
        return self._run_here()


def beside(fn: Callable[[], T]) -> Beside[T]:
    """Start ``fn()`` beside the caller (a forked child when possible)."""
    return Beside(fn)


def beside_fed(fn: Callable[[Callable[[], object]], T]) -> Beside[T]:
    """Start ``fn(get)`` beside the caller; ``get()`` returns what :meth:`Beside.feed` hands
    over (waiting for it in a child). Call ``feed`` before ``result``."""
    return Beside(fn, fed=True)
