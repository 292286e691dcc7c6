"""Tests of rbctrl.core.io: atomic writes and JSON encoding."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from rbctrl.core.io import to_jsonable, write_atomic, write_json
from rbctrl.errors import ExportError


def test_jsonable_values():
    """Arrays become lists, numpy scalars Python numbers, NaN and inf None."""
    out = to_jsonable({"a": np.array([1.0, np.nan]), "b": np.int64(3), "c": (np.inf, np.True_)})
    assert out == {"a": [1.0, None], "b": 3, "c": [None, True]}
    json.dumps(out, allow_nan=False)


def test_atomic_write_keeps_old_file_on_failure(tmp_path, monkeypatch):
    """A failed write leaves the previous file intact and no temporary file behind."""
    path = tmp_path / "x.json"
    write_json(path, {"v": 1})

    def boom(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(ExportError, match="disk full"):
        write_atomic(path, "new")
    assert json.loads(path.read_text()) == {"v": 1}
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]
