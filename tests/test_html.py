"""The HTML reports (`--format html`, kinident/report/html.py, calibration_html.py): one
self-contained page per result (analysis, pose selection, calibration) with its tables, the
causes and remedies, the warnings and the plots inlined as data URIs.

The page is checked as HTML (every parameter a table row, every image a PNG data URI, nothing
fetched from anywhere), and rendered in headless Chromium (Debian's `chromium`), which must
show the table and every image; a screenshot of it is saved (into $IDENTIFY_SCREENSHOTS if set,
else the test's temporary folder). Without a browser that part skips, saying so.
"""
from __future__ import annotations

import base64
import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")

import kinident  # noqa: E402
from kinident.cli import main  # noqa: E402
from kinident.io import robot_from_dict  # noqa: E402
from kinident.report import formats, render  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


class Page(HTMLParser):
    """The parts of a page the tests look at."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.rows, self.images, self.refs, self.h2, self._in_h2 = 0, [], [], [], False
        self._in_body_table = False
        self.tables = 0
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.tables += 1
        if tag == "tbody" and self.tables == 1:
            self._in_body_table = True
        if tag == "tr" and self._in_body_table:
            self.rows += 1
        if tag == "img":
            self.images.append(a)
        for key in ("src", "href"):
            if key in a:
                self.refs.append(a[key])
        if tag in ("script", "link", "iframe", "object", "embed"):
            self.refs.append(f"<{tag}>")
        self._in_h2 = tag == "h2"

    def handle_endtag(self, tag):
        if tag == "tbody":
            self._in_body_table = False
        if tag == "h2":
            self._in_h2 = False

    def handle_data(self, data):
        if self._in_h2:
            self.h2.append(data)


@pytest.fixture(scope="module")
def analysis():
    return kinident.analyze("puma560", "fixed-point", profiles=False, sweep="8,16,32")


def test_html_is_a_registered_format():
    assert "html" in formats(kinident.Analysis) and "html" in formats(kinident.Selection)
    assert "html" in formats(kinident.Calibration)


def test_page_is_self_contained(analysis):
    text = render(analysis, "html")
    page = Page(text)
    assert page.rows == len(analysis.parameters)
    assert {"Parameters", "Causes and remedies", "Notes", "Plots"} <= set(page.h2)
    assert len(page.images) == 3  # singular values, status, rank against poses
    for img in page.images:
        assert img["alt"]
        head, data = img["src"].split(",", 1)
        assert head == "data:image/png;base64"
        assert base64.b64decode(data).startswith(b"\x89PNG\r\n\x1a\n")
    assert all(r.startswith("data:") for r in page.refs), page.refs  # no link, script or remote resource
    assert not re.search(r"https?://|url\(|@import", text)
    for p in analysis.parameters:  # the causes and remedies are on the page
        if p.note:
            assert p.note.replace("'", "&#x27;").split(":")[0] in text


def test_text_is_escaped(tmp_path):
    robot = robot_from_dict({"name": "<script>alert(1)</script>", "convention": "mdh",
                             "joints": [{"a": 0, "alpha": 0, "d": 0, "theta": 0}, {"a": 0.3, "alpha": 90, "d": 0.1,
                                                                                    "theta": 0}]})
    text = render(kinident.analyze(robot, "pose", profiles=False), "html")
    assert "<script>" not in text and "&lt;script&gt;" in text


@pytest.fixture(scope="module")
def selection():
    return kinident.select_poses("puma560", "position", count=10, poses=150, noise="20um")


def test_selection_page(selection):
    text = render(selection, "html")
    page = Page(text)
    assert len(page.images) == 3 and page.rows == 5  # coverage, criterion and tips; O1..O5
    assert {"Settings", "Observability indices", "The bound", "Predicted accuracy after calibration",
            "The chosen poses", "Plots"} <= set(page.h2)
    assert page.tables == 3 and "D-efficiency" in text and "the identifiable set" in text
    for pose in selection.poses():  # every chosen pose, by its candidate number
        assert f"<td class=\"num\">{pose['candidate']}</td>" in text


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    data = tmp_path_factory.mktemp("cal") / "data.csv"
    assert main(["simulate", "puma560", "--method", "position", "--poses", "40", "--seed", "3",
                 "--output", str(data)]) == 0
    return kinident.calibrate("puma560", str(data), method="position")


def test_calibration_page(calibration, tmp_path, capsys):
    text = render(calibration, "html")
    page = Page(text)
    assert page.rows == len(calibration.parameters)  # the parameter table first
    assert {"Parameters", "Per-pose residuals", "Plots"} <= set(page.h2)
    assert len(page.images) == 2  # residuals, corrections in multiples of σ
    assert all(r.startswith("data:") for r in page.refs)
    assert "the 10 largest after the fit of 40" in text
    assert "all 40 poses" in render(calibration, "html", per_pose=True)
    out = tmp_path / "cal.html"
    data = calibration.experiment.source
    assert main(["calibrate", "puma560", "--method", "position", "--data", data, "--format", "html",
                 "--output", str(out)]) == 0
    assert out.read_text().startswith("<!DOCTYPE html>")


def test_cli_writes_html(tmp_path, capsys):
    out = tmp_path / "a.html"
    assert main(["analyze", "puma560", "--method", "fixed-point", "--no-profile", "--format", "html",
                 "--output", str(out)]) == 0
    assert out.read_text().startswith("<!DOCTYPE html>")


# -- rendered in a browser -------------------------------------------------------------------------
CHECK = """<script>
window.addEventListener('load', function () {
  var images = Array.prototype.slice.call(document.images).map(function (i) {
    var r = i.getBoundingClientRect();
    return {complete: i.complete, natural: [i.naturalWidth, i.naturalHeight], shown: [r.width, r.height]};
  });
  var t = document.querySelector('table'), r = t.getBoundingClientRect();
  var pre = document.createElement('pre');
  pre.id = 'check';
  pre.textContent = JSON.stringify({images: images, table: {shown: [r.width, r.height], rows: t.rows.length}});
  document.body.appendChild(pre);
});
</script>"""


def _browser() -> str:
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("no headless browser (chromium) found: install Debian's chromium (apt-get install chromium) "
                "to render the HTML report")


def _run(browser, tmp_path, *args) -> str:
    profile = tmp_path / "profile"
    proc = subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", *args], capture_output=True, text=True,
                          timeout=180)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def _rendered(tmp_path, text: str, rows: int, images: int, name: str) -> None:
    """Chromium shows the page's first table with its rows and every image; a screenshot is kept."""
    browser = _browser()
    probe = tmp_path / "probe.html"  # the page plus a script that measures it (the page has none)
    probe.write_text(text.replace("</body>", CHECK + "</body>"))
    dom = _run(browser, tmp_path, "--window-size=1280,2000", "--dump-dom", probe.as_uri())
    found = re.search(r'<pre id="check">(.*?)</pre>', dom, re.S)
    assert found, dom[-2000:]
    check = json.loads(found.group(1).replace("&quot;", '"'))
    assert check["table"]["rows"] == rows + 1  # and the header
    assert min(check["table"]["shown"]) > 100
    assert len(check["images"]) == images
    for img in check["images"]:
        assert img["complete"] and img["natural"][0] >= 600 and img["natural"][1] >= 400
        assert img["shown"][0] > 300 and img["shown"][1] > 150  # displayed, not a broken-image icon
    page = tmp_path / "report.html"
    page.write_text(text)
    shots = Path(os.environ.get("IDENTIFY_SCREENSHOTS", tmp_path))
    shot = shots / f"{name}.png"
    _run(browser, tmp_path, "--window-size=1280,5200", f"--screenshot={shot}", page.as_uri())
    assert shot.read_bytes().startswith(b"\x89PNG")
    print(f"screenshot: {shot}")


def test_chromium_shows_the_analysis_table_and_every_image(tmp_path, analysis):
    _rendered(tmp_path, render(analysis, "html"), len(analysis.parameters), 3, "html-report")


def test_chromium_shows_the_selection_page(tmp_path, selection):
    _rendered(tmp_path, render(selection, "html"), 5, 3, "html-poses")


def test_chromium_shows_the_calibration_page(tmp_path, calibration):
    _rendered(tmp_path, render(calibration, "html"), len(calibration.parameters), 2, "html-calibration")
