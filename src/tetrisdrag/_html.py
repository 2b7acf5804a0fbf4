"""Small HTML tables for notebooks' rich display (``_repr_html_``)."""

from __future__ import annotations

from html import escape


def table(rows, header=None, caption=None) -> str:
    """An HTML table of ``rows`` (sequences of cells), each cell escaped."""
    parts = ["<table>"]
    if caption:
        parts.append(f"<caption style='text-align:left'><b>{escape(caption)}</b></caption>")
    if header:
        parts.append("<tr>" + "".join(f"<th>{escape(str(h))}</th>" for h in header) + "</tr>")
    for row in rows:
        parts.append("<tr>" + "".join(f"<td>{escape(str(c))}</td>" for c in row) + "</tr>")
    parts.append("</table>")
    return "".join(parts)


def fields(pairs, caption=None) -> str:
    """A two-column table of ``(name, value)`` pairs."""
    return table([(name, value) for name, value in pairs], caption=caption)
