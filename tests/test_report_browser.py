"""The reports as a reader sees them: headless Chromium at 1280 px must show every claim's verdict.

A small run (two thesis studies with claims) goes into a results folder that also holds a
few committed baseline studies, so the index lists claims of realistic length. Chromium
takes 1280 x 900 screenshots of the index and of the two fresh studies' reports (kept in
$CJOINT_SCREENSHOT_DIR when set) and, in the same run, lays each page out with a measuring
script (tests/browser_support.py): the verdict header and every verdict cell must lie inside the
viewport and inside their table's scrolling box, and where a verdict cell falls in the
screenshot, the screenshot must show that cell's background colour there.

Skips with a message where Chromium is not installed (.ci/install-browser installs it).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from browser_support import HEIGHT, WIDTH, Layout, chromium, rgb, verdict_layout

from runner.cli import main

ROOT = Path(__file__).resolve().parent.parent
FRESH = ("fig4_2_linear_tau2", "table4_2_torque_fit")  # free_vibration (10 000 points) and torque_fit: ~7 s
# stored studies whose long names and claim ids make the index's claim table as wide as a full run's does
# (the claim table comes out ~1560 px wide here, the full baseline's ~1575 px)
COPIED = ("ch6_3_fig6_5_frequency_response_vary_tau", "ch6_3_fig6_4_frequency_response_vary_Im",
          "fig3_2_rk4_vs_adaptive", "ch6_3_fig6_3_error_time_series", "backbone_ch4_tau1_tau3", "ch4_fig4_7_jump_tau1")
PAGES = ("index.html", *(f"{name}/report.html" for name in FRESH))

EXE = chromium()
pytestmark = pytest.mark.skipif(EXE is None, reason="headless Chromium not found (install Debian's chromium, "
                                                    "e.g. .ci/install-browser, or set CJOINT_CHROMIUM)")


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("browser") / "results"
    out.mkdir()
    for name in COPIED:  # stored results only: `cjoint run` below writes the reports over all of them
        shutil.copytree(ROOT / "results" / "baseline" / name, out / name)
    studies = [str(ROOT / "studies" / "thesis" / f"{name}.yaml") for name in FRESH]
    assert main(["run", *studies, "--out", str(out), "-q", "--workers", "1"]) == 0
    return out


@pytest.fixture(scope="module")
def profile(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("chromium-profile")


@pytest.fixture(scope="module")
def pages(results, profile, tmp_path_factory) -> dict[str, tuple[Layout, Path]]:
    """Each page's layout and screenshot, from one Chromium run per page."""
    keep = os.environ.get("CJOINT_SCREENSHOT_DIR")
    folder = Path(keep) if keep else tmp_path_factory.mktemp("screenshots")
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for page in PAGES:
        png = folder / (page.replace("/", "--") + ".png")
        out[page] = (verdict_layout(EXE, profile, results / page, png), png)
    return out


def test_screenshots_are_1280_wide(pages):
    from PIL import Image

    for page, (layout, png) in pages.items():
        assert layout.width == WIDTH, page
        with Image.open(png) as image:
            assert image.size == (WIDTH, HEIGHT), page
            assert len(image.convert("L").resize((64, 64)).getcolors(4096)) > 2, f"{page}: blank screenshot"


def _check_verdicts_visible(page: str, layout: Layout, png: Path) -> int:
    """Assert every verdict is visible; returns how many verdicts were also found in the screenshot."""
    from PIL import Image

    assert layout.width == WIDTH
    tables = [t for t in layout.tables if t.id == "verdicts"]
    assert tables, f"{page}: no verdict table (headers of the tables found: {[t.headers for t in layout.tables]})"
    table = tables[0]
    assert table.cells, f"{page}: the verdict table has no rows"
    hidden = [f"header: {table.header.hidden_because}"] if table.header.hidden_because else []
    hidden += [f"row {i} ({c.text}): {c.hidden_because}" for i, c in enumerate(table.cells) if c.hidden_because]
    assert not hidden, (f"{page}: verdicts not visible at {WIDTH} px, table {table.width:.0f} px wide, columns "
                        f"{table.headers}:\n  " + "\n  ".join(hidden[:8]))
    checked = 0
    with Image.open(png) as image:  # the screenshot shows the verdicts' colours where the layout puts them
        pixels = image.convert("RGB")
        for c in table.cells:
            colour = rgb(c.background)
            if colour is None or c.painted is None or c.painted[3] > HEIGHT - 2:
                continue
            x, y = int(c.painted[0]) + 2, int(c.painted[1]) + 2  # inside the coloured box, away from the word
            seen = pixels.getpixel((x, y))
            assert all(abs(a - b) <= 4 for a, b in zip(seen, colour)), (
                f"{page}: verdict {c.text!r} at ({x}, {y}) should show {colour}, the screenshot shows {seen}")
            checked += 1
    return checked


@pytest.mark.parametrize("page", [p for p in PAGES if p != "index.html"])
def test_study_report_shows_every_verdict_at_1280(pages, page):
    # a report's verdict table is near the top: its verdicts' colours must be in the 900 px screenshot
    assert _check_verdicts_visible(page, *pages[page]) > 0, f"{page}: no coloured verdict above the fold"


def test_index_shows_every_verdict_at_1280(pages):
    _check_verdicts_visible("index.html", *pages["index.html"])
