"""A store of formed LMI blocks shared by the programs of one cutting-plane run (private).

The cutting planes of :mod:`rbctrl.synthesis.cutting_plane` re-solve the program of
:mod:`rbctrl.synthesis._program` each round with every earlier vertex again: within
:func:`reuse_blocks`, :meth:`rbctrl.synthesis._sdp.LmiProgram.add_terms` forms each distinct
block (its variables, F0 and terms) once and hands the same read-only arrays to the next
program, and :func:`sparse_rows` converts each block to the IPM's CSR rows once.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import numpy as np
import scipy.sparse as sp

__all__ = ["active", "reuse_blocks", "sparse_rows"]

#: Blocks already formed, by their data, while :func:`reuse_blocks` is active (else None).
_STORE: dict | None = None


@contextlib.contextmanager
def reuse_blocks() -> Iterator[None]:
    """Within the context, ``LmiProgram.add_terms`` forms a block once per distinct data
    (variables, F0, terms) and hands the same read-only arrays to every program that adds it
    again (the cutting-plane rounds re-solve with the earlier vertices' blocks), and
    :func:`sparse_rows` converts each block once. The store is dropped on exit."""
    global _STORE
    outer = _STORE
    _STORE = {} if outer is None else outer
    try:
        yield
    finally:
        _STORE = outer


def sparse_rows(fk: np.ndarray) -> sp.csr_matrix:
    """``fk`` (nx, d, d) as a CSR matrix of shape (nx, d²), once per block under
    :func:`reuse_blocks`."""
    if _STORE is None:
        return sp.csr_matrix(fk.reshape(len(fk), -1))
    key = ("csr", id(fk))
    hit = _STORE.get(key)
    if hit is None or hit[0] is not fk:
        hit = (fk, sp.csr_matrix(fk.reshape(len(fk), -1)))
        _STORE[key] = hit
    return hit[1]


def active() -> dict | None:
    """The store while :func:`reuse_blocks` is active, else None."""
    return _STORE
