"""Headless Chromium for the report tests: a screenshot, and where each page's verdict column is drawn.

The layout is measured by the browser itself: a copy of the page gets a short script at the
end of its body that reads ``getBoundingClientRect`` of every verdict header and cell and
writes the result into the DOM, and ``chromium --dump-dom`` prints that DOM. No driver
package is needed, only Debian's ``chromium`` (see .ci/install-browser).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from dataclasses import dataclass
from html import unescape
from pathlib import Path

WIDTH, HEIGHT = 1280, 900
PROBE_ID = "cjoint-layout-probe"

# Runs after the page has been laid out; reports, for every table with a "verdict" header, whether the
# header and each verdict cell lie inside the viewport and inside every box that clips them (a scrolling
# .wide box clips what is scrolled off to its right).
PROBE = r"""
<script>(function () {
  function where(el) {
    const r = el.getBoundingClientRect(), s = getComputedStyle(el);
    const out = {rect: [r.left, r.top, r.right, r.bottom], text: el.textContent.trim(), why: "", bg: "", paint: null};
    for (const e of [el, ...el.querySelectorAll("*")]) {  // the cell's colour, or its badge's
      const bg = getComputedStyle(e).backgroundColor, p = e.getBoundingClientRect();
      if (bg && bg !== "transparent" && !/^rgba\(.*,\s*0\)$/.test(bg) && p.width > 4 && p.height > 4) {
        out.bg = bg; out.paint = [p.left, p.top, p.right, p.bottom]; break;
      }
    }
    if (r.width <= 0 || r.height <= 0 || s.visibility === "hidden") { out.why = "not drawn"; return out; }
    const right = document.documentElement.clientWidth;
    if (r.left < -0.5 || r.right > right + 0.5) {
      out.why = "outside the " + right + " px viewport (x " + Math.round(r.left) + ".." + Math.round(r.right) + ")";
      return out;
    }
    for (let a = el.parentElement; a && a !== document.documentElement; a = a.parentElement) {
      if (!/(auto|scroll|hidden|clip)/.test(getComputedStyle(a).overflowX)) continue;
      const b = a.getBoundingClientRect();
      if (r.left < b.left - 0.5 || r.right > b.right + 0.5) {
        out.why = "clipped by its scrolling box (cell x " + Math.round(r.left) + ".." + Math.round(r.right)
                  + ", box x " + Math.round(b.left) + ".." + Math.round(b.right) + ")";
        return out;
      }
    }
    return out;
  }
  const tables = [];
  for (const t of document.querySelectorAll("table")) {
    const heads = [...t.querySelectorAll("thead th")];
    const names = heads.map(th => th.textContent.trim());
    const i = names.findIndex(n => n.toLowerCase().startsWith("verdict"));
    if (i < 0) continue;
    const cells = [...t.querySelectorAll("tbody tr")].map(tr => tr.children[i]).filter(Boolean).map(where);
    tables.push({id: t.id, headers: names, header: where(heads[i]), cells: cells,
                 table_width: t.getBoundingClientRect().width});
  }
  const pre = document.createElement("pre");
  pre.hidden = true;  // takes no room: the screenshot of this copy is the page as written
  pre.id = "PROBE_ID";
  pre.textContent = JSON.stringify({width: innerWidth, client_width: document.documentElement.clientWidth,
                                    tables: tables});
  document.body.appendChild(pre);
})();</script>
""".replace("PROBE_ID", PROBE_ID)


def chromium() -> str | None:
    """The Chromium executable ($CJOINT_CHROMIUM, else chromium / chromium-browser on PATH), or None."""
    for name in (os.environ.get("CJOINT_CHROMIUM"), "chromium", "chromium-browser"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def _run(exe: str, profile: Path, args: list[str]) -> subprocess.CompletedProcess:
    # no network, no first-run work, no sandbox (tests run as root in containers); a fresh profile per test
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           f"--user-data-dir={profile}", f"--window-size={WIDTH},{HEIGHT}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)


@dataclass
class VerdictCell:
    text: str
    rect: tuple[float, float, float, float]  # left, top, right, bottom in CSS px from the page's top left
    background: str  # the cell's (or its badge's) computed CSS colour "rgb(r, g, b)"; "" when it has none
    painted: tuple[float, float, float, float] | None  # the box drawn in that colour (the cell or its badge)
    hidden_because: str  # "" when the cell is drawn where a reader sees it at this width


@dataclass
class VerdictTable:
    id: str
    headers: list[str]
    header: VerdictCell
    cells: list[VerdictCell]
    width: float


@dataclass
class Layout:
    width: int
    client_width: int
    tables: list[VerdictTable]


def verdict_layout(exe: str, profile: Path, page: Path, png: Path | None = None) -> Layout:
    """Lay ``page`` out at WIDTH px in Chromium and say where each verdict header and cell is drawn;
    with ``png``, the same browser run also takes the WIDTH x HEIGHT screenshot.

    Works on a copy beside the page (so its relative links resolve); the copy is removed."""
    probe = page.with_name(f".layout-probe-{page.name}")
    text = page.read_text(encoding="utf-8")
    if "</body>" not in text:
        raise ValueError(f"{page} has no </body>")
    probe.write_text(text.replace("</body>", PROBE + "</body>", 1), encoding="utf-8")
    try:
        shot = [f"--screenshot={png}"] if png is not None else []
        done = _run(exe, profile, [*shot, "--dump-dom", probe.resolve().as_uri()])
    finally:
        probe.unlink(missing_ok=True)
    found = re.search(rf'<pre[^>]*\bid="{PROBE_ID}"[^>]*>(.*?)</pre>', done.stdout, re.DOTALL)
    if not found:
        raise RuntimeError(f"chromium printed no layout for {page} (exit {done.returncode}): {done.stderr[-2000:]}")
    if png is not None and not png.is_file():
        raise RuntimeError(f"chromium wrote no screenshot of {page} (exit {done.returncode}): {done.stderr[-2000:]}")
    data = json.loads(unescape(found.group(1)))

    def cell(d: dict) -> VerdictCell:
        return VerdictCell(d["text"], tuple(d["rect"]), d["bg"], tuple(d["paint"]) if d["paint"] else None, d["why"])

    tables = [VerdictTable(t["id"], t["headers"], cell(t["header"]), [cell(c) for c in t["cells"]], t["table_width"])
              for t in data["tables"]]
    return Layout(data["width"], data["client_width"], tables)


def rgb(css: str) -> tuple[int, int, int] | None:
    """(r, g, b) of an opaque CSS colour "rgb(r, g, b)"; None for a transparent one."""
    m = re.fullmatch(r"rgba?\((\d+),\s*(\d+),\s*(\d+)(?:,\s*([\d.]+))?\)", css.strip())
    if not m or (m.group(4) is not None and float(m.group(4)) < 1):
        return None
    return int(m.group(1)), int(m.group(2)), int(m.group(3))
