"""Fixed margins and cheap axes for the report's figures.

Laying a figure out costs more than drawing it: matplotlib's constrained layout measures
every tick label (a full text layout per label) before the draw measures them again, the
automatic title position measures the axes' tick labels once more, and log axes label their
ticks in mathtext (a parser built at the first label). The report's figures have a known
shape (a column of joint panels, or a row of two), so their margins are given in inches
instead (:func:`fixed_margins`), titles sit at the top of their axes, log axes carry decade
ticks labelled in Unicode superscripts (``10⁻³``, :func:`log_decades`), and traces longer
than a few points per pixel are drawn through their per-pixel extremes (:func:`thin`),
which is the envelope the rasteriser would draw anyway.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullLocator

__all__ = ["Margins", "fixed_margins", "log_decades", "pow10_label", "thin"]

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


class Margins:
    """Margins and gaps of a grid of axes [in].

    ``left``/``right``/``bottom``/``top``: from the figure's edges to the grid of axes;
    ``hgap``: between rows, ``wgap``: between columns.
    """

    def __init__(self, left=0.9, right=0.2, bottom=0.55, top=0.4, hgap=0.15, wgap=0.9):
        self.left, self.right, self.bottom, self.top = left, right, bottom, top
        self.hgap, self.wgap = hgap, wgap


def fixed_margins(fig: Figure, rows: int, cols: int, margins: Margins | None = None) -> None:
    """Place the grid of ``rows`` × ``cols`` axes of ``fig`` with margins given in inches.

    ``subplots_adjust`` takes fractions of the figure for the edges and fractions of the
    mean axes size for the gaps: with a figure W × H [in], left = l / W, and the row gap
    hspace = g_h / h_ax with h_ax = (H − b − t − (rows − 1) g_h) / rows (likewise wspace).
    """
    m = margins or Margins()
    w, h = fig.get_size_inches()
    ax_h = (h - m.bottom - m.top - (rows - 1) * m.hgap) / rows
    ax_w = (w - m.left - m.right - (cols - 1) * m.wgap) / cols
    fig.subplots_adjust(
        left=m.left / w,
        right=1.0 - m.right / w,
        bottom=m.bottom / h,
        top=1.0 - m.top / h,
        hspace=m.hgap / ax_h,
        wspace=m.wgap / ax_w,
    )


def pow10_label(value: float, _pos=None) -> str:
    """``10ᵏ`` in Unicode superscripts for a power of ten (k an integer), else ``""``."""
    if not value > 0:
        return ""
    k = np.log10(value)
    if abs(k - round(k)) > 1e-9:
        return ""
    return "10" + str(int(round(k))).translate(_SUPERSCRIPT)


def log_decades(ax, numticks: int = 6) -> None:
    """Decade ticks on ``ax``'s log y axis (at most ``numticks``), labelled without
    mathtext, and no minor ticks."""
    ax.yaxis.set_major_locator(LogLocator(base=10.0, numticks=numticks))
    ax.yaxis.set_major_formatter(FuncFormatter(pow10_label))
    ax.yaxis.set_minor_locator(NullLocator())


def thin(x: np.ndarray, y: np.ndarray, buckets: int = 1200) -> tuple[np.ndarray, np.ndarray]:
    """The points of the trace (x, y) a raster of ``buckets`` columns shows: in each of
    ``buckets`` runs of consecutive samples, the first, the smallest and the largest
    (in their order), and the last sample; the trace itself when it is shorter than four
    points per bucket.

    Every sample lies within the [min, max] of its run, so the thinned line spans the
    same values over each run as the full one (the per-column envelope).
    """
    x, y = np.asarray(x), np.asarray(y)
    n = y.shape[0]
    if n <= 4 * buckets:
        return x, y
    size = -(-n // buckets)
    nb = -(-n // size)
    pad = nb * size - n
    yy = np.concatenate([y, np.full(pad, y[-1])]) if pad else y
    runs = yy.reshape(nb, size)
    base = np.arange(nb) * size
    keep = np.concatenate(
        [base, base + np.argmin(runs, axis=1), base + np.argmax(runs, axis=1), [n - 1]]
    )
    keep = np.unique(np.minimum(keep, n - 1))
    return x[keep], y[keep]
