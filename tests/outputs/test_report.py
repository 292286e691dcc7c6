"""Tests of rbctrl.outputs.report: one offline page, escaped text, embedded figures."""

from __future__ import annotations

import base64

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rbctrl.outputs.report import Section, matrix_html, render_report, write_report  # noqa: E402


def test_text_is_escaped_and_figures_embedded(tmp_path):
    """Text is HTML-escaped and a PNG is embedded byte for byte as a data URI."""
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png = tmp_path / "f.png"
    fig.savefig(png)
    plt.close(fig)
    s = Section("A <b>title</b>").text("x < y & z").figure(png, "a figure")
    html = render_report("T", [s], summary={"k": "v"}, animation="animation.html")
    assert "A &lt;b&gt;title&lt;/b&gt;" in html and "x &lt; y &amp; z" in html
    data = base64.b64encode(png.read_bytes()).decode()
    assert f"data:image/png;base64,{data}" in html
    assert "http://" not in html and "https://" not in html
    assert "<iframe src='animation.html'" in html


def test_matrix_and_write(tmp_path):
    """A matrix renders every entry, and the page is written atomically to disk."""
    html = matrix_html(np.array([[1.5, -2.0], [3.25, 4.0]]))
    for v in ("1.5", "-2", "3.25", "4"):
        assert f"<td>{v}</td>" in html
    path = write_report(tmp_path / "r.html", "Title", [Section("S").table(["a", "b"], [[1, 2.0]])])
    assert path.read_text().startswith("<!DOCTYPE html>")
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
