"""The offline HTML report of a demo run: one page, figures embedded, no network.

The page holds what was done, the paper's values beside ours, K, γ, the certificate, the
paper's claims as measured ratios, every figure (PNG as base64 data URIs) and the
animation in an ``<iframe>`` of ``animation.html`` beside it.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from rbctrl.core.io import write_atomic

__all__ = ["Section", "matrix_html", "render_report", "table_html", "write_report"]

_STYLE = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.7em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:.25em .6em;
text-align:right;font-variant-numeric:tabular-nums}th{background:#f3f3f3}
td.l,th.l{text-align:left}pre{background:#f7f7f7;padding:.8em;overflow-x:auto}
.ok{color:#0a0;font-weight:600}.bad{color:#c00;font-weight:600}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#555}iframe{width:100%;height:560px;border:1px solid #ccc}
"""


class Section:
    """A titled part of the report: paragraphs, raw HTML blocks and figures."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.parts: list[str] = []

    def text(self, paragraph: str) -> Section:
        """Append a paragraph (escaped)."""
        self.parts.append(f"<p>{html.escape(paragraph)}</p>")
        return self

    def raw(self, block: str) -> Section:
        """Append trusted HTML produced by this module's helpers."""
        self.parts.append(block)
        return self

    def pre(self, text: str) -> Section:
        """Append preformatted text (escaped)."""
        self.parts.append(f"<pre>{html.escape(text)}</pre>")
        return self

    def figure(self, png: str | Path, caption: str) -> Section:
        """Embed a PNG file as a data URI."""
        data = base64.b64encode(Path(png).read_bytes()).decode("ascii")
        self.parts.append(
            f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
        return self

    def table(self, header: Sequence[str], rows: Sequence[Sequence]) -> Section:
        """Append a table; floats are printed with 6 significant digits."""
        self.parts.append(table_html(header, rows))
        return self

    def html(self) -> str:
        """The section as HTML."""
        return f"<h2>{html.escape(self.title)}</h2>\n" + "\n".join(self.parts)


def _cell(value, digits: int = 6) -> str:
    if isinstance(value, (bool, np.bool_)):
        return '<span class="ok">yes</span>' if value else '<span class="bad">no</span>'
    if isinstance(value, (float, np.floating)):
        return "—" if not np.isfinite(value) else f"{float(value):.{digits}g}"
    return html.escape(str(value))


def table_html(header: Sequence[str], rows: Sequence[Sequence], *, digits: int = 6) -> str:
    """An HTML table; the first column is left-aligned, floats get ``digits`` digits."""
    head = "".join(
        f'<th class="{"l" if i == 0 else ""}">{html.escape(h)}</th>' for i, h in enumerate(header)
    )
    body = "".join(
        "<tr>"
        + "".join(
            f'<td class="{"l" if i == 0 else ""}">{_cell(v, digits)}</td>' for i, v in enumerate(r)
        )
        + "</tr>"
        for r in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"


def matrix_html(M, digits: int = 4) -> str:
    """A matrix as a small HTML table."""
    M = np.atleast_2d(np.asarray(M, dtype=float))
    rows = "".join("<tr>" + "".join(f"<td>{x:.{digits}g}</td>" for x in row) + "</tr>" for row in M)
    return f"<table>{rows}</table>"


def render_report(
    title: str,
    sections: Sequence[Section],
    *,
    summary: Mapping[str, str] | None = None,
    animation: str | None = None,
) -> str:
    """The whole page as a string (no external resource is referenced)."""
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        # Script errors land in #rbctrl-errors, where the browser tests read them.
        '<pre id="rbctrl-errors" hidden></pre><script>window.addEventListener("error",'
        ' e => { document.getElementById("rbctrl-errors").textContent += e.message + "\\n"; });'
        "</script>",
    ]
    if summary:
        parts.append(table_html(["summary", ""], list(summary.items())))
    parts += [s.html() for s in sections]
    if animation:
        src = html.escape(animation)
        parts.append(
            f"<h2>Animation</h2><p>Open <a href='{src}'>{src}</a> on its own for full "
            f"screen.</p><iframe src='{src}' title='animation'></iframe>"
        )
    parts.append("</body></html>")
    return "\n".join(parts)


def write_report(path: str | Path, title: str, sections: Sequence[Section], **kwargs) -> Path:
    """Render and write the report atomically."""
    return write_atomic(path, render_report(title, sections, **kwargs))
