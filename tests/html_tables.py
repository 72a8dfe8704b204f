"""Test helper: what an HTML page states in its tables, read with the standard library's parser.

The runner writes verdicts as data (verdicts.json) and never reads its pages back; the
tests read the pages, to check what a reader sees, not what the code meant to write.
"""

from __future__ import annotations

from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path


@dataclass(frozen=True)
class PageVerdict:
    """One row of a page's verdict table, as the page states it."""

    study: str
    claim: str
    verdict: str
    cells: tuple[str, ...]  # the row's cell texts, in the order of the table's headers


def index_verdicts(path: Path) -> list[PageVerdict]:
    """The rows of the verdict table (``id="verdicts"``) of an index or study report page."""
    return [PageVerdict(attrs["data-study"], attrs["data-claim"], attrs["data-verdict"], cells)
            for attrs, cells in table_rows(path, "verdicts")]


def index_studies(path: Path) -> list[str]:
    """The studies an index lists (its table ``id="studies"``), in order."""
    return [attrs["data-study"] for attrs, _ in table_rows(path, "studies")]


def table_rows(path: Path, table_id: str) -> list[tuple[dict[str, str], tuple[str, ...]]]:
    """(data-* attributes, cell texts) of each row of the page's table ``id=table_id`` that has data attributes."""
    parser = _TableParser(table_id)
    parser.feed(Path(path).read_text(encoding="utf-8"))
    parser.close()
    return parser.rows


class _TableParser(HTMLParser):
    def __init__(self, table_id: str) -> None:
        super().__init__()
        self.table_id = table_id
        self.rows: list[tuple[dict[str, str], tuple[str, ...]]] = []
        self._in_table = False
        self._row: dict[str, str] | None = None
        self._cells: list[str] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if tag == "table" and a.get("id") == self.table_id:
            self._in_table = True
        elif self._in_table and tag == "tr" and any(k.startswith("data-") for k in a):
            self._row, self._cells = {k: v for k, v in a.items() if k.startswith("data-")}, []
        elif self._row is not None and tag == "td":
            self._cell = []

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)

    def handle_endtag(self, tag: str) -> None:
        if tag == "td" and self._cell is not None:
            self._cells.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.append((self._row, tuple(self._cells)))
            self._row = None
        elif tag == "table" and self._in_table:
            self._in_table = False


def table_headers(path: Path, table_id: str) -> list[str]:
    """The header cells of the page's table ``id=table_id``, in order."""
    parser = _HeaderParser(table_id)
    parser.feed(Path(path).read_text(encoding="utf-8"))
    parser.close()
    return parser.headers


class _HeaderParser(HTMLParser):
    def __init__(self, table_id: str) -> None:
        super().__init__()
        self.table_id = table_id
        self.headers: list[str] = []
        self._in_table = False
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "table" and dict(attrs).get("id") == self.table_id:
            self._in_table = True
        elif self._in_table and tag == "th":
            self._cell = []

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)

    def handle_endtag(self, tag: str) -> None:
        if tag == "th" and self._cell is not None:
            self.headers.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "table":
            self._in_table = False
