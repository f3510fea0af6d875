"""The HTML report (and its DOT and Markdown siblings) of the paper's Case 2, rendered in a
real headless browser: Chromium, which scripts/install.sh installs from Debian's packages.

The browser lays the page out; a script added to a copy of it measures, in the browser, where
each edge of the SVG begins and ends, and which box of the goal list each end touches: one
box an atom, and the ring's edges a closed cycle."""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import pytest

from va2pddl import api, report
from va2pddl.explain import Explanation

from .conftest import TEMPLATES

ROOMS = TEMPLATES / "rooms"

MEASURE = """
<script>
const near = (p, r) => p.x >= r.x - 4 && p.x <= r.x + r.width + 4
                    && p.y >= r.y - 4 && p.y <= r.y + r.height + 4;
const svg = document.querySelector("svg.needs");
const boxes = [...svg.querySelectorAll("g.node")].map(g => ({
  atom: g.dataset.atom, box: g.querySelector("rect").getBBox() }));
const edges = [...svg.querySelectorAll("path.edge")].map(p => {
  const a = p.getPointAtLength(0), b = p.getPointAtLength(p.getTotalLength());
  return { from: boxes.filter(n => near(a, n.box)).map(n => n.atom),
           to: boxes.filter(n => near(b, n.box)).map(n => n.atom),
           ring: p.classList.contains("ring-edge") };
});
const out = document.createElement("pre");
out.id = "measured";
out.textContent = JSON.stringify({ atoms: boxes.map(n => n.atom), edges });
document.body.appendChild(out);
</script>
"""


def _browser() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    assert found, "Chromium is missing: bash scripts/install.sh installs it"
    return found


@pytest.fixture(scope="module")
def case2() -> Explanation:
    e = api.explain(api.load(ROOMS / "domain.va", ROOMS / "case2.va"), timeout=120)
    assert e.status == "layout" and e.ring
    return e


def _chromium(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [_browser(), "--headless", "--no-sandbox", "--disable-gpu", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_the_browser_draws_one_box_an_atom_and_the_ring_closed(case2, tmp_path):
    page = tmp_path / "measure.html"
    page.write_text(report.as_html(case2).replace("</body>", MEASURE + "</body>"))
    r = _chromium("--dump-dom", page.as_uri())
    found = re.search(r'<pre id="measured">(.*?)</pre>', r.stdout, re.S)
    assert found, r.stderr[-2000:]
    measured = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    assert measured["atoms"] == list(case2.goal_list)
    for edge in measured["edges"]:  # each end on exactly one box
        assert len(edge["from"]) == 1 and len(edge["to"]) == 1, edge
    chain = [(e["from"][0], e["to"][0]) for e in measured["edges"] if not e["ring"]]
    goals = list(case2.goal_list)
    assert chain == list(zip(goals, goals[1:], strict=False))
    # the ring: following the edges from its first atom comes back to it through all of it
    successor = {e["from"][0]: e["to"][0] for e in measured["edges"]}
    ring = list(case2.ring)
    walk = [ring[0]]
    while len(walk) <= len(ring):
        walk.append(successor[walk[-1]])
    assert walk == [*ring, ring[0]]
    assert any(e["ring"] for e in measured["edges"])


def test_the_page_is_self_contained_and_renders(case2, tmp_path):
    html = report.as_html(case2)
    assert not re.search(r"(src|href)=\"(https?:)?//", html) and "<script" not in html
    for text in ("layout problem", "trust: confirmed", "semi_e_robAt(room5)", "Repairs"):
        assert text in html
    assert html.count("trust: confirmed") == 1  # in its box, not again in the text block
    page = tmp_path / "report.html"
    page.write_text(html)
    shot = tmp_path / "report.png"
    r = _chromium(f"--screenshot={shot}", "--window-size=1100,900", page.as_uri())
    assert shot.exists(), r.stderr[-2000:]
    data = shot.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000


def test_dot_and_markdown_carry_the_same_graph(case2):
    dot = report.as_dot(case2)
    edges = re.findall(r'"([^"]+)" -> "([^"]+)"', dot)
    goals = list(case2.goal_list)
    assert edges == [*zip(goals, goals[1:], strict=False), (goals[-1], case2.ring[0])]
    assert dot.count("constraint=false") == 1  # the ring's closing edge, drawn back
    md = report.as_markdown(case2)
    assert report.needs_svg(case2) in md


def test_the_cli_writes_html_and_dot(tmp_path, runner):
    from va2pddl.cli import app

    out = tmp_path / "r.html"
    args = [str(ROOMS / "domain.va"), str(ROOMS / "case2.va"), "--repairs", "0"]
    result = runner.invoke(app, ["explain", *args, "--format", "html", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith("<!DOCTYPE html>")
    result = runner.invoke(app, ["explain", *args, "--format", "dot"])
    assert result.exit_code == 0 and "digraph needs {" in result.stdout
