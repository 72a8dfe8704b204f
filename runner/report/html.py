"""A few helpers to write plain, valid HTML without a template engine (everything escaped).

The pages are meant to be opened from disk: one inline style sheet, images by relative
links, and at most one inline script (sorting and filtering the verdict tables; the page
reads the same without it). Nothing is loaded from the network.
"""

from __future__ import annotations

import math
from html import escape
from typing import Any, Iterable, Sequence

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 78em; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { background: #dff3df; } .fail { background: #f8d7d7; } .nc { background: #fff2c6; }
.verdict { font-weight: bold; white-space: nowrap; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; }
.finding { margin: 0.5em 0; padding: 0.5em 0.75em; border-left: 4px solid #c33; background: #fbeeee; }
.error { padding: 0.5em 0.75em; border-left: 4px solid #c90; background: #fff6dd; }
.muted { color: #666; font-size: 0.9em; } code { font-size: 0.95em; }
.wide { overflow-x: auto; max-width: 100%; }
table.claims { width: 100%; table-layout: fixed; }
table.claims td { overflow-wrap: anywhere; } table.claims th { overflow-wrap: normal; }
table.claims td.verdict { white-space: normal; }
table.sortable th { cursor: pointer; user-select: none; }
table.sortable th[aria-sort="ascending"]::after { content: " \25B2"; }
table.sortable th[aria-sort="descending"]::after { content: " \25BC"; }
.filters { display: flex; flex-wrap: wrap; gap: 0.5em 1em; align-items: center; }
""".strip()

VERDICT_CLASS = {"pass": "pass", "fail": "fail", "not comparable": "nc"}


def esc(value: Any) -> str:
    return escape(str(value), quote=True)


def number(value: Any, digits: int = 4) -> str:
    """A number for a table cell ("" for missing or NaN); a list column's cell (``attractor_shares``) item by item."""
    if value is None:
        return ""
    if isinstance(value, (list, tuple)) or getattr(value, "ndim", 0) == 1:
        return ", ".join(number(v, digits) for v in list(value))
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.{digits}g}"
    return str(value)


def share(value: float) -> str:
    return "" if value is None or math.isnan(value) else f"{100 * value:.3g} %"


def verdict_cell(verdict: Any) -> str:
    word = str(verdict)
    return f'<td class="verdict {VERDICT_CLASS.get(word, "")}">{esc(word)}</td>'


def table(headers: Sequence[str], rows: Iterable[str], attrs: str = "", colgroup: str = "") -> str:
    """A table from ready ``<tr>`` rows (see ``tr``), in a box that scrolls sideways when the table is wider than
    the page (so a wide case table never pushes the page's other content off screen); ``colgroup``: ready
    ``<col>`` elements."""
    head = "".join(f"<th>{esc(h)}</th>" for h in headers)
    cols = f"<colgroup>{colgroup}</colgroup>" if colgroup else ""
    return (f"<div class=\"wide\"><table{(' ' + attrs) if attrs else ''}>{cols}<thead><tr>{head}</tr></thead>"
            f"<tbody>{''.join(rows)}</tbody></table></div>")


def tr(cells: Iterable[str], **attrs: Any) -> str:
    """A row of ready cells (``td``, ``verdict_cell``); keyword arguments become attributes (data_x -> data-x)."""
    extra = "".join(f' {k.replace("_", "-")}="{esc(v)}"' for k, v in attrs.items())
    return f"<tr{extra}>{''.join(cells)}</tr>"


def td(text: Any, cls: str = "", raw: bool = False) -> str:
    """A cell; ``raw`` when ``text`` is HTML already (a link)."""
    content = str(text) if raw else esc(text)
    return f'<td class="{cls}">{content}</td>' if cls else f"<td>{content}</td>"


def link(href: str, text: Any, wrap: bool = False) -> str:
    """A link; ``wrap``: the text may break after underscores (see ``breakable``)."""
    return f'<a href="{esc(href)}">{breakable(text) if wrap else esc(text)}</a>'


def breakable(text: Any) -> str:
    """Escaped text that a narrow cell may break after an underscore (``ch4_fig4_3`` rather than mid-word)."""
    return esc(text).replace("_", "_<wbr>")


def figure(src: str, caption: str) -> str:
    return (f'<figure><a href="{esc(src)}"><img src="{esc(src)}" alt="{esc(caption)}"></a>'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def page(title: str, body: str, script: str = "") -> str:
    """A whole page; ``script`` is inline JavaScript run at the end of the body (no ``</script>`` inside)."""
    if "</script" in script.lower():
        raise ValueError("an inline script cannot contain </script>")
    tail = f"\n<script>\n{script}\n</script>" if script else ""
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1"><title>{esc(title)}</title>'
            f"<style>{STYLE}</style></head><body>\n{body}{tail}\n</body></html>\n")
