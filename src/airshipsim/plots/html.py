"""The pieces of a self-contained HTML report: its style sheet, an embedded figure, a table."""

import base64
import html
from pathlib import Path

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; color: #222; line-height: 1.4 }
h1 { font-size: 1.6em } h2 { margin-top: 2em; border-bottom: 1px solid #ccc }
figure { display: inline-block; width: 48%; margin: 0.5% ; vertical-align: top }
figure img { width: 100% } figcaption { font-size: 0.85em; color: #444 }
table { border-collapse: collapse; font-size: 0.78em; margin: 1em 0 } td, th { border: 1px solid #ddd; padding: 3px 6px }
th { background: #f3f3f3 } .holds { color: #176b2c; font-weight: bold } .fails { color: #a31515; font-weight: bold }
.scroll { overflow-x: auto }
"""


def image_uri(path: Path) -> str:
    """The PNG file ``path`` as a data URI, for a page that holds its figures."""
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def table_html(rows: list[dict], columns: list[str]) -> str:
    """``rows`` as an HTML table of ``columns`` (numbers to three digits; a verdict coloured)."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = []
    for row in rows:
        cells = []
        for c in columns:
            value = row.get(c, "")
            text = f"{value:.3g}" if isinstance(value, float) else str(value)
            css = ' class="holds"' if text == "holds" else (' class="fails"' if text == "contradicted" else "")
            cells.append(f"<td{css}>{html.escape(text)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f'<div class="scroll"><table><tr>{head}</tr>{"".join(body)}</table></div>'
