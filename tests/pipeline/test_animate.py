"""Tests of rbctrl.pipeline.animate: a results folder replayed as offline HTML."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import DesignFileError
from rbctrl.pipeline.animate import run_animate


def test_a_folder_without_results_is_refused(tmp_path):
    """A folder without results.json raises DesignFileError."""
    with pytest.raises(DesignFileError):
        run_animate(tmp_path, tmp_path / "a.html")


def test_animation_from_results(sim_dir):
    """The circle is replayed (design found via results.json) into ≤ 3 MB of offline HTML."""
    sim_dir = sim_dir[0]
    out = sim_dir / "animation.html"
    info = run_animate(sim_dir, out)
    html = out.read_text()
    assert info.size_bytes == out.stat().st_size <= 3_000_000
    assert info.n_frames > 10
    assert '<script src="http' not in html and 'href="http' not in html
    data = np.load(sim_dir / "trajectories.npz")
    assert data["circle/hinf/q"].shape[1] == 2


def test_animation_of_a_loaded_design_does_not_read_it_again(sim_dir, monkeypatch):
    """Given the design already loaded, the replay does not load (and re-verify) the design
    file a second time, and writes the same page as the replay that reads it."""
    import rbctrl.pipeline.animate as animate_module

    folder, sim = sim_dir
    loaded = sim.design  # the design run_simulate loaded
    read_again = run_animate(folder, folder / "read.html")

    def refuse(*args, **kwargs):
        raise AssertionError("the design was loaded again")

    monkeypatch.setattr(animate_module, "load_design", refuse)
    given = run_animate(folder, folder / "given.html", design=loaded)
    assert given.size_bytes == read_again.size_bytes
    assert (folder / "given.html").read_bytes() == (folder / "read.html").read_bytes()
