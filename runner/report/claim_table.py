"""The verdict table of the index and the study reports: column order, widths, and sort and filter.

Study, claim and verdict come first, so the verdict is on screen whatever the width;
the table has a fixed layout with column widths that add up to 100 %, and long text
wraps inside its cell instead of pushing columns off the right edge. Clicking a column
header sorts by it (numbers as numbers, empty cells last); the index adds a text box and
a verdict menu that filter its rows. All of it is a few lines of inline JavaScript:
the pages open from disk, without a network or a CDN, and read fine with scripts off.
"""

from __future__ import annotations

from ..compare.verdict import Verdict
from ..reference.verdicts_file import ClaimVerdict
from ..wording import unit_suffix
from . import html as h

# header -> share of the table's width (%), in the order the cells are written
COLUMNS = {"claim": 12, "verdict": 8, "worst deviation": 9, "claimed": 17, "computed": 15, "type": 9, "source": 11,
           "share outside": 6, "reason": 13}
STUDY_WIDTH = 11  # the index's extra first column; the others shrink in proportion
VERDICT_HEADERS = list(COLUMNS)


def verdict_table(study_column: bool, rows: list[str]) -> str:
    """The table ``id="verdicts"`` (with a study column first on the index)."""
    widths = dict(COLUMNS)
    if study_column:
        scale = (100 - STUDY_WIDTH) / 100
        widths = {"study": STUDY_WIDTH, **{k: v * scale for k, v in widths.items()}}
    cols = "".join(f'<col style="width:{w:.1f}%">' for w in widths.values())
    return h.table(list(widths), rows, 'id="verdicts" class="claims sortable"', colgroup=cols)


def verdict_rows(study: str, verdicts: list[ClaimVerdict], study_link: str | None = None) -> list[str]:
    """Rows of the verdict table (the index passes ``study_link`` for its study column)."""
    rows = []
    for v in verdicts:
        cells = [h.td(h.link(study_link, study, wrap=True), raw=True)] if study_link is not None else []
        cells += [h.td(h.breakable(v.claim), raw=True), h.verdict_cell(v.verdict),
                  h.td(f"{h.number(v.worst_deviation)}{unit_suffix(v.deviation_unit)}".strip()
                       if h.number(v.worst_deviation) else "", "num"),
                  h.td(v.statement + (f" — “{v.quote}”" if v.quote else "")), h.td(v.computed),
                  h.td(v.type), h.td(v.source), h.td(h.share(v.fraction_outside), "num"), h.td(v.reason)]
        rows.append(h.tr(cells, data_study=study, data_claim=v.claim, data_verdict=str(v.verdict)))
    return rows


def filter_controls(n_rows: int) -> str:
    """The text box and verdict menu over the index's verdict table (used by ``SCRIPT``)."""
    options = "".join(f'<option value="{h.esc(v)}">{h.esc(v)}</option>' for v in Verdict)
    return ('<p class="filters"><label>Filter <input id="claim-filter" type="search" '
            'placeholder="study, claim, source, reason ..." size="32"></label> '
            f'<label>verdict <select id="verdict-filter"><option value="">any</option>{options}</select></label> '
            f'<span id="claim-count" class="muted">{n_rows} of {n_rows} shown</span> '
            '<span class="muted">Click a column header to sort.</span></p>')


SCRIPT = r"""
(function () {
  "use strict";
  function key(cell) {
    var text = (cell.getAttribute("data-sort") || cell.textContent).trim();
    if (/^[-+]?(\d|\.\d)/.test(text)) { var n = parseFloat(text); if (!isNaN(n)) return n; }
    return text.toLowerCase();
  }
  function compare(x, y) {
    if (x === y) return 0;
    if (x === "") return 1;
    if (y === "") return -1;
    if (typeof x !== typeof y) return typeof x === "number" ? -1 : 1;
    return x < y ? -1 : 1;
  }
  document.querySelectorAll("table.sortable").forEach(function (table) {
    var heads = Array.prototype.slice.call(table.tHead.rows[0].cells);
    heads.forEach(function (th, col) {
      th.tabIndex = 0;
      th.title = "sort by " + th.textContent;
      function sort() {
        var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
        var up = th.getAttribute("aria-sort") !== "ascending";
        heads.forEach(function (other) { other.removeAttribute("aria-sort"); });
        th.setAttribute("aria-sort", up ? "ascending" : "descending");
        rows.sort(function (a, b) {
          var x = key(a.cells[col]), y = key(b.cells[col]), c = compare(x, y);
          return x === "" || y === "" ? c : (up ? c : -c);
        });
        rows.forEach(function (row) { body.appendChild(row); });
      }
      th.addEventListener("click", sort);
      th.addEventListener("keydown", function (e) { if (e.key === "Enter" || e.key === " ") { e.preventDefault(); sort(); } });
    });
  });
  var box = document.getElementById("claim-filter"), menu = document.getElementById("verdict-filter");
  var table = document.getElementById("verdicts"), count = document.getElementById("claim-count");
  if (!box || !menu || !table) return;
  function filter() {
    var words = box.value.toLowerCase().split(/\s+/).filter(Boolean), verdict = menu.value, shown = 0;
    Array.prototype.forEach.call(table.tBodies[0].rows, function (row) {
      var text = row.textContent.toLowerCase();
      var show = (!verdict || row.getAttribute("data-verdict") === verdict) &&
                 words.every(function (w) { return text.indexOf(w) >= 0; });
      row.hidden = !show;
      if (show) shown += 1;
    });
    if (count) count.textContent = shown + " of " + table.tBodies[0].rows.length + " shown";
  }
  box.addEventListener("input", filter);
  menu.addEventListener("change", filter);
})();
""".strip()
