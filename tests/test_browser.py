"""Browser tests of the offline HTML exports, in headless Chromium (skipped without one)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from chromium import require_chromium, run_page

from rbctrl.outputs.animation import Track, export_animation

RR_URDF = Path(__file__).resolve().parents[1] / "urdf" / "rr_planar.urdf"

pytestmark = pytest.mark.slow


def _rr_animation(path: Path, opacity: float = 1.0) -> Path:
    model, _, visual = pin.buildModelsFromUrdf(str(RR_URDF), package_dirs=[str(RR_URDF.parent)])
    t = np.linspace(0.0, 3.0, 91)
    q = np.column_stack([0.8 * np.sin(t), 0.5 + np.sin(0.7 * t)])
    tracks = [
        Track("hinf", q, t, opacity=opacity),
        Track("pd", q + 0.2, t, color=(0.85, 0.3, 0.2), opacity=0.4 * opacity, offset=(0, 0.3, 0)),
    ]
    ref = np.column_stack([0.3 * np.cos(t), np.zeros_like(t), -0.3 + 0.1 * np.sin(t)])
    export_animation(model, visual, tracks, path, fps=30, reference_path=ref, title="RR test")
    return path


def test_animation_page_renders_without_errors(tmp_path):
    """animation.html replays its scene in Chromium with no script error and draws the robots."""
    require_chromium()
    run = run_page(_rr_animation(tmp_path / "animation.html"), tmp_path)
    assert run.page_errors == []
    assert run.console_errors == []
    replayed = re.search(r'<body[^>]*data-rbctrl-commands="(\d+)"', run.dom)
    assert replayed and int(replayed.group(1)) > 10  # the replay script ran to its end
    img = run.pixels()
    assert img.shape[:2] == (600, 800)
    assert img.std(axis=(0, 1)).max() > 0.05  # not a blank canvas
    # The same scene with (nearly) invisible robots has the same camera, grid and path: the
    # robots themselves change a visible number of pixels.
    blank = run_page(_rr_animation(tmp_path / "ghost.html", opacity=1e-6), tmp_path).pixels()
    changed = np.abs(img - blank).max(axis=2) > 0.1
    assert np.count_nonzero(changed) > 300


def test_demo_report_and_animation_render(quick_demo, tmp_path):
    """The demo's report.html and animation.html load in Chromium without script errors."""
    require_chromium()
    out, status = quick_demo
    assert status == 0
    for name, size in (("report.html", (1000, 1400)), ("animation.html", (800, 600))):
        run = run_page(out / name, tmp_path, window_size=size, budget_ms=5000)
        assert run.page_errors == [], name
        assert run.console_errors == [], name
        assert run.pixels().std(axis=(0, 1)).max() > 0.05, name  # not a blank page
