"""Tests of rbctrl.report.figure_layout: fixed margins, decade labels, thinned traces."""

import numpy as np
from matplotlib.figure import Figure

from rbctrl.report.figure_layout import Margins, fixed_margins, pow10_label, thin


def test_fixed_margins_are_the_inches_asked_for():
    """The grid of axes starts l inches from the left and b from the bottom, rows are g_h
    inches apart and columns g_w inches apart, whatever the figure's size."""
    for w, h, rows, cols in ((7.2, 4.6, 2, 1), (11.0, 5.0, 1, 2), (13.2, 10.2, 7, 3)):
        fig = Figure(figsize=(w, h))
        m = Margins(left=0.9, right=0.2, bottom=0.55, top=0.4, hgap=0.3, wgap=0.8)
        fixed_margins(fig, rows, cols, m)
        axes = [fig.add_subplot(rows, cols, i + 1) for i in range(rows * cols)]
        boxes = [ax.get_position() for ax in axes]
        assert np.isclose(min(b.x0 for b in boxes) * w, m.left)
        assert np.isclose((1 - max(b.x1 for b in boxes)) * w, m.right)
        assert np.isclose(min(b.y0 for b in boxes) * h, m.bottom)
        assert np.isclose((1 - max(b.y1 for b in boxes)) * h, m.top)
        if rows > 1:
            assert np.isclose((boxes[0].y0 - boxes[cols].y1) * h, m.hgap)
        if cols > 1:
            assert np.isclose((boxes[1].x0 - boxes[0].x1) * w, m.wgap)


def test_pow10_label_writes_decades_in_superscripts():
    """Powers of ten read 10ᵏ with k in Unicode superscripts; other values are unlabelled."""
    assert pow10_label(1e-3) == "10⁻³"
    assert pow10_label(1.0) == "10⁰"
    assert pow10_label(1e12) == "10¹²"
    assert pow10_label(3e-3) == "" and pow10_label(0.0) == "" and pow10_label(-10.0) == ""


def test_thin_keeps_the_envelope_of_every_run():
    """A thinned trace keeps its end points, is a subsequence of the samples, and over every
    run of samples it spans the same minimum and maximum as the full trace."""
    rng = np.random.default_rng(3)
    x = np.arange(10_007) * 1e-3
    y = np.cumsum(rng.standard_normal(x.size))
    xt, yt = thin(x, y, buckets=100)
    assert 100 < xt.size <= 3 * 100 + 1
    assert xt[0] == x[0] and xt[-1] == x[-1] and yt[-1] == y[-1]
    idx = np.searchsorted(x, xt)
    assert np.array_equal(x[idx], xt) and np.array_equal(y[idx], yt)
    assert np.all(np.diff(idx) > 0)
    size = -(-x.size // 100)
    for start in range(0, x.size, size):
        run = slice(start, start + size)
        kept = yt[(idx >= start) & (idx < start + size)]
        assert kept.min() == y[run].min() and kept.max() == y[run].max()


def test_thin_leaves_short_traces_alone():
    """A trace of at most four points per bucket is returned as it is."""
    x = np.linspace(0, 1, 400)
    xt, yt = thin(x, np.sin(x), buckets=100)
    assert xt is x or np.array_equal(xt, x)
    assert np.array_equal(yt, np.sin(x))
