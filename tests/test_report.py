"""The report of a real run: HTML that parses, links that exist, a verdict for every claim, the findings.

The study is the undamped linear oscillator theta'' + a theta = 0 (and two damped
variants), whose analytic solution 0.1 cos(2t) and period pi are the reference; one
claim is wrong on purpose, as a thesis number can be, and must come out as a fail with
its note in a plain sentence.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from html_tables import index_studies, index_verdicts, table_headers

from runner.cli import main
from runner.report import write_index

STUDY = """
name: linear_oscillator
kind: free_vibration
title: "Linear oscillator against its analytic solution"
source: analytic
reference: claims.yaml
model:
  inertia: 1.0
  damping: 0.0
  torque: {law: polynomial, a: 4.0, y: 0.0}
  gravity: {mode: "off"}
initial: {theta: 0.1, omega: 0.0}
simulation: {t_end: 10, dt: 0.01, method: dop853, rtol: 1.0e-10, atol: 1.0e-12}
sweep:
  parameters:
    model.damping: [0.0, 0.4, 0.8]
"""

CLAIMS = """
study: linear_oscillator
source: analytic solution of theta'' + 4 theta = 0
claims:
  - {id: analytic_curve, type: series, source: "0.1 cos 2t", file: analytic.csv, x: time, y: theta,
     atol: 1.0e-4, where: {model.damping: 0}}
  - {id: period_pi, type: scalar, source: "2 pi / sqrt(4)", quantity: period_mean, value: 3.14159265, unit: s,
     rtol: 1.0e-4, where: {model.damping: 0}}
  - {id: thesis_period, type: scalar, source: "a thesis table", quote: "the period is 2.5 s", quantity: period_mean,
     value: 2.5, unit: s, rtol: 0.02, where: {model.damping: 0},
     note: "the source writes T0 where T0^2 belongs"}
  - {id: damping_slows, type: trend, source: "omega_d = sqrt(4 - B^2/4)", quantity: period_mean,
     along: model.damping, expected: increasing}
  - {id: decays, type: ordering, source: "damping", greater: theta_max_abs, smaller: theta_final,
     where: {model.damping: 0.8}}
  - {id: no_gravity, type: qualitative, source: "the study", quantity: model.gravity.mode, expected: "off"}
  - {id: not_computed, type: scalar, source: "elsewhere", quantity: amplitude_up, value: 1.0, unit: rad, rtol: 0.1}
"""

EXPECTED = {"analytic_curve": "pass", "period_pi": "pass", "thesis_period": "fail", "damping_slows": "pass",
            "decays": "pass", "no_gravity": "pass", "not_computed": "not comparable"}

VOID = {"meta", "img", "br", "hr", "link", "input", "col", "wbr"}


class StrictHTML(HTMLParser):
    """Checks that every element is closed in order, and collects the local files the page links."""

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.links: list[str] = []
        self.images: list[str] = []
        self.errors: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a["src"])
        if tag == "a" and not a["href"].startswith(("http:", "https:", "#")):
            self.links.append(a["href"])
        if tag not in VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
        else:
            self.stack.pop()


def parse(path: Path) -> StrictHTML:
    parser = StrictHTML()
    parser.feed(path.read_text(encoding="utf-8"))
    parser.close()
    assert not parser.errors and not parser.stack, (parser.errors, parser.stack)
    return parser


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    base = tmp_path_factory.mktemp("report")
    ref = base / "reference"
    ref.mkdir()
    (ref / "claims.yaml").write_text(CLAIMS)
    t = np.linspace(0, 10, 1001)
    rows = "\n".join(f"{a:.6f},{math.degrees(0.1 * math.cos(2 * a)):.12g}" for a in t)
    (ref / "analytic.csv").write_text("# theta = 0.1 cos(2 t), in degrees\ntime [s],theta [deg]\n" + rows + "\n")
    (base / "study.yaml").write_text(STUDY)
    out = base / "results"
    code = main(["run", str(base / "study.yaml"), "--out", str(out), "--reference", str(ref), "-q", "--workers", "1"])
    assert code == 0
    return out, ref


def test_study_report_parses_links_existing_files_and_judges_every_claim(run):
    out, _ = run
    report = out / "linear_oscillator" / "report.html"
    page = parse(report)
    assert page.images, "the report shows figures"
    for href in page.images + page.links:
        assert (report.parent / href).is_file(), href
    assert "plots/claim-analytic_curve.png" in page.images  # the reference/tube/result overlay
    assert "plots/free_vibration.png" in page.images  # the kind's own figure
    verdicts = {v.claim: v.verdict for v in index_verdicts(report)}
    assert verdicts == EXPECTED
    text = report.read_text()
    assert "the source writes T0 where T0^2 belongs" in text  # the fail's reason, in the finding
    assert "a thesis table says “the period is 2.5 s”" in text
    for section in ("Parameters (SI)", "Provenance", "Cases and derived scalars"):
        assert section in text


def test_index_covers_every_claim_and_links_the_study_reports(run):
    out, _ = run
    index = out / "index.html"
    page = parse(index)
    for href in page.links + page.images:
        assert (out / href).is_file(), href
    rows = index_verdicts(index)
    assert {(v.study, v.claim, v.verdict) for v in rows} == {("linear_oscillator", c, v) for c, v in EXPECTED.items()}
    assert "linear_oscillator/report.html" in page.links
    assert index_studies(index) == ["linear_oscillator"]


def test_report_command_regenerates_from_stored_results(run):
    out, ref = run
    study = out / "linear_oscillator"
    for f in (study / "report.html", out / "index.html", study / "plots" / "claim-analytic_curve.png"):
        f.unlink()
    assert main(["report", str(out), "--reference", str(ref)]) == 0
    assert {v.claim: v.verdict for v in index_verdicts(study / "report.html")} == EXPECTED
    assert (study / "plots" / "claim-analytic_curve.png").is_file()
    assert len(index_verdicts(out / "index.html")) == len(EXPECTED)
    assert main(["report", str(study), "--reference", str(ref)]) == 0  # one study folder
    assert main(["report", str(ref)]) == 2  # no stored study there


def test_an_invalid_claims_file_stops_the_run_before_anything_is_written(tmp_path, capsys):
    ref = tmp_path / "reference"
    ref.mkdir()
    (ref / "claims.yaml").write_text(CLAIMS.replace("type: trend", "type: tendency"))
    (tmp_path / "study.yaml").write_text(STUDY)
    out = tmp_path / "results"
    assert main(["run", str(tmp_path / "study.yaml"), "--out", str(out), "--reference", str(ref), "-q"]) == 2
    assert "claims.yaml" in capsys.readouterr().err
    assert not out.exists()


def test_report_with_an_invalid_claims_file_shows_the_error_and_exits_2(run, tmp_path):
    out, _ = run
    broken = tmp_path / "reference"
    broken.mkdir()
    (broken / "claims.yaml").write_text(CLAIMS.replace("study: linear_oscillator", "study: another_study"))
    assert main(["report", str(out), "--reference", str(broken)]) == 2
    page = out / "linear_oscillator" / "report.html"
    parse(page)
    assert "could not be used" in page.read_text() and "another_study" in page.read_text()
    assert index_verdicts(page) == []


def _strict_json(path: Path) -> dict:
    def no_constant(name):
        raise AssertionError(f"{path} holds {name}, which is not JSON")

    return json.loads(path.read_text(encoding="utf-8"), parse_constant=no_constant)


def _reported(run) -> Path:
    """The fixture's results with reports from the right claims (another test rewrites them with broken ones)."""
    out, ref = run
    assert main(["report", str(out), "--reference", str(ref)]) == 0
    return out


def test_verdicts_json_states_every_claim_with_its_deviation_and_unit(run):
    out = _reported(run)
    data = _strict_json(out / "linear_oscillator" / "verdicts.json")
    assert (data["study"], data["kind"], data["reference"], data["cases"], data["ok"], data["error"]) == (
        "linear_oscillator", "free_vibration", "claims.yaml", 3, 3, "")
    claims = {c["claim"]: c for c in data["claims"]}
    assert {k: c["verdict"] for k, c in claims.items()} == EXPECTED
    wrong = claims["thesis_period"]
    # the undamped period is pi (omega = sqrt(a / I) = 2), measured to the period_pi claim's rtol 1e-4
    assert wrong["worst_deviation"] == pytest.approx(math.pi - 2.5, abs=1e-4 * math.pi)
    assert wrong["deviation_unit"] == "s"
    assert wrong["statement"] == "period_mean = 2.5 s (rtol 0.02)"
    assert wrong["quote"] == "the period is 2.5 s" and wrong["note"] == "the source writes T0 where T0^2 belongs"
    assert claims["not_computed"]["worst_deviation"] is None  # NaN is written as null
    assert "amplitude_up" in claims["not_computed"]["reason"]


def test_the_index_is_drawn_from_the_verdicts_files(run, tmp_path):
    out = _reported(run)
    copy = tmp_path / "results"
    shutil.copytree(out, copy)
    path = copy / "linear_oscillator" / "verdicts.json"
    data = json.loads(path.read_text())
    for claim in data["claims"]:
        if claim["claim"] == "period_pi":
            claim["verdict"] = "fail"  # a verdict the claims would not give: only the file can say it
    path.write_text(json.dumps(data))
    index = write_index(copy, [copy / "linear_oscillator"])
    assert {v.claim: v.verdict for v in index_verdicts(index)} == {**EXPECTED, "period_pi": "fail"}
    (copy / "linear_oscillator" / "verdicts.json").unlink()
    index = write_index(copy, [copy / "linear_oscillator"])
    assert index_verdicts(index) == [] and "no readable verdicts.json" in index.read_text()
    assert "Errno" not in index.read_text() and "report was never written" in index.read_text()


def test_diff_compares_the_verdicts_when_both_folders_have_them(run, tmp_path, capsys):
    out = tmp_path / "results"
    shutil.copytree(_reported(run), out)
    baseline = tmp_path / "baseline"
    shutil.copytree(out, baseline)
    capsys.readouterr()
    assert main(["diff", str(out), str(baseline), "--report", str(tmp_path / "same.md")]) == 0
    assert f"{len(EXPECTED)} claim verdicts" in capsys.readouterr().out
    path = baseline / "linear_oscillator" / "verdicts.json"
    data = json.loads(path.read_text())
    data["claims"] = [dict(c, verdict="pass") if c["claim"] == "thesis_period" else c for c in data["claims"]]
    path.write_text(json.dumps(data))
    assert main(["diff", str(out), str(baseline), "--report", str(tmp_path / "changed.md")]) == 1
    printed = capsys.readouterr().out
    assert "thesis_period" in printed and "pass in the baseline, fail now" in printed
    data["claims"] = [c for c in data["claims"] if c["claim"] != "thesis_period"]
    path.write_text(json.dumps(data))
    assert main(["diff", str(out), str(baseline), "--report", str(tmp_path / "gone.md")]) == 2
    assert "no verdict in the baseline" in capsys.readouterr().out


def test_index_claim_table_leads_with_the_verdict_and_sorts_and_filters_without_a_network(run):
    out = _reported(run)
    index = out / "index.html"
    headers = table_headers(index, "verdicts")
    assert headers[:3] == ["study", "claim", "verdict"]
    rows = index_verdicts(index)
    assert {r.cells[2] for r in rows} == set(EXPECTED.values())  # the third cell is the verdict the row states
    text = index.read_text()
    assert 'id="claim-filter"' in text and 'id="verdict-filter"' in text
    assert [f'<option value="{v}">' in text for v in ("pass", "fail", "not comparable")] == [True] * 3
    scripts = re.findall(r"<script([^>]*)>(.*?)</script>", text, re.DOTALL)
    assert len(scripts) == 1 and scripts[0][0] == ""  # inline, no src: nothing is loaded from a CDN
    assert "addEventListener(\"click\"" in scripts[0][1] and "data-verdict" in scripts[0][1]
    assert "http" not in text.replace("http-equiv", "")  # no link off the machine at all
    # the table cannot be wider than the page: a fixed layout whose column widths add up to 100 %
    assert 'class="claims sortable"' in text and "table.claims { width: 100%; table-layout: fixed; }" in text
    table = text[text.index('id="verdicts"'):]
    widths = [float(w) for w in re.findall(r'<col style="width:([\d.]+)%">', table[:table.index("</colgroup>")])]
    assert len(widths) == len(headers) and sum(widths) == pytest.approx(100, abs=0.5)
    # the study report's table leads with claim and verdict too, and a wide case table scrolls in its box
    report = out / "linear_oscillator" / "report.html"
    assert table_headers(report, "verdicts")[:2] == ["claim", "verdict"]
    assert ".wide { overflow-x: auto;" in report.read_text()
    assert report.read_text().count('<div class="wide">') >= 3  # verdicts, cases, parameters, provenance


def test_counts_read_as_english_and_missing_files_as_a_sentence(run, tmp_path, capsys):
    out, _ = run
    one = tmp_path / "reference"
    one.mkdir()
    (one / "claims.yaml").write_text("study: linear_oscillator\nsource: a test\nclaims:\n"
                                     "  - {id: lost_curve, type: series, source: a figure, file: curves/lost.csv, "
                                     "x: time, y: theta, atol: 1.0e-3}\n")
    copy = tmp_path / "results"
    shutil.copytree(out, copy)
    capsys.readouterr()
    assert main(["report", str(copy), "--reference", str(one)]) == 0
    assert "(1 study, 1 claim: 0 pass, 0 fail, 1 not comparable)" in capsys.readouterr().out
    page = (copy / "linear_oscillator" / "report.html").read_text()
    assert "<p>1 claim from <code>claims.yaml</code>" in page and "3 of 3 cases ok" in page
    assert "1 study in" in (copy / "index.html").read_text()
    [row] = index_verdicts(copy / "linear_oscillator" / "report.html")
    assert row.verdict == "not comparable"
    assert row.cells[-1] == "the reference series file curves/lost.csv is not in the reference folder"
    assert "Errno" not in page and str(one) not in page


def test_claim_words_print_no_dimensionless_unit_and_no_empty_parentheses():
    from runner.compare.verdict import Verdict
    from runner.reference.claim_results import claim_statement, fmt_value
    from runner.reference.claims_file import ScalarClaim
    from runner.reference.verdicts_file import ClaimVerdict
    from runner.report import disagreement
    from runner.wording import counted

    claim = ScalarClaim(id="one_term", type="scalar", source="thesis Ch. 3.1", quantity="rel_error_max", value=0,
                        unit="1", atol=0.01)
    assert claim_statement(claim) == "rel_error_max = 0 (atol 0.01)"  # not "= 0 1"
    assert fmt_value(0.0179466, "1") == "0.0179466" and fmt_value(2.5, "s") == "2.5 s"
    word = ClaimVerdict("bends", "qualitative", "thesis Fig. 4.4A", "bend: softening", Verdict.FAIL, "hardening")
    assert disagreement(word) == ("thesis Fig. 4.4A says bend: softening; the computed physics gives hardening. "
                                  "Why: the claims file records no explanation yet; the cause is not known")
    assert [counted(n, "claim") for n in (0, 1, 2)] == ["0 claims", "1 claim", "2 claims"]
    assert [counted(n, "study") for n in (1, 26)] == ["1 study", "26 studies"]


def test_report_junit_names_every_study_and_claim_and_json_states_the_verdicts(run, tmp_path, capsys):
    out, ref = run
    copy = tmp_path / "results"
    shutil.copytree(out, copy)
    (tmp_path / "plain.yaml").write_text(STUDY.replace("name: linear_oscillator", "name: no_claims")
                                         .replace("reference: claims.yaml\n", "").split("sweep:")[0])
    assert main(["run", str(tmp_path / "plain.yaml"), "--out", str(copy), "-q", "--workers", "1", "--no-report"]) == 0
    xml = tmp_path / "ci" / "report.xml"
    capsys.readouterr()
    assert main(["report", str(copy), "--reference", str(ref), "--junit", str(xml), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    assert [s["study"] for s in data["studies"]] == ["linear_oscillator", "no_claims"]
    assert {c["claim"]: c["verdict"] for c in data["studies"][0]["claims"]} == EXPECTED
    assert data["totals"] == {"pass": 5, "fail": 1, "not comparable": 1}
    root = ET.parse(xml).getroot()
    cases = {(c.get("classname"), c.get("name")): c for c in root.iter("testcase")}
    assert {k[0] for k in cases} == {"linear_oscillator", "no_claims"}
    assert {n for s, n in cases if s == "linear_oscillator"} == set(EXPECTED)
    outcome = {"pass": None, "fail": "failure", "not comparable": "skipped"}
    for claim, verdict in EXPECTED.items():
        children = [c.tag for c in cases[("linear_oscillator", claim)]]
        assert children == ([outcome[verdict]] if outcome[verdict] else []), claim
    failure = cases[("linear_oscillator", "thesis_period")].find("failure")
    # the undamped period is pi: the claimed 2.5 s is off by pi - 2.5 = 0.642 s
    assert failure.get("message").startswith(f"fail: worst deviation {math.pi - 2.5:.3g} s;")
    assert cases[("no_claims", "no reference claims")].find("skipped") is not None
    assert (root.get("tests"), root.get("failures")) == (str(len(cases)), "1")
