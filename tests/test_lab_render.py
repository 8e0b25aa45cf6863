"""The chapters in a real JupyterLab read as the book does (jupyterlab-myst renders the MyST).

JupyterLab (the project's, with jupyterlab-myst and jupytext, as `make lab` and the Binder
image have them) opens two chapters as notebooks in headless Chromium. In every rendered
Markdown cell there must be no raw MyST left: no directive options (``:class:``,
``:label:``), no roles (``{cite}``, ``{ref}``), no targets (``(label)=``) and no unrendered
``$...$`` math. And every solution must be collapsed: its gated ``{solution-start}`` shows as
a closed dropdown, and each of its code cells shows as a collapsed placeholder (the cells
carry ``jupyter: source_hidden, outputs_hidden``, which ``book.tooling canonical`` writes).
"""

from __future__ import annotations

import re

import jupytext
import pytest

from book import lab_drag
from book.browser import chromium
from classroom.student import solution_code_cells
from tests.helpers import ROOT

pytestmark = [pytest.mark.lab, pytest.mark.server]

CHAPTERS = ["chapters/02-random-processes.md", "chapters/04-modes.md"]
RAW = [(":class:", re.compile(r"(?m)^:class:")), (":label:", re.compile(r"(?m)^:label:")),
       ("{cite}", re.compile(r"\{cite\}")), ("{ref}", re.compile(r"\{(ref|numref|doc)\}")),
       # a MyST target names its label in ASCII (rendered math can print "(Δt)=")
       ("(label)=", re.compile(r"(?m)^\([A-Za-z0-9_-]+\)=\s*$")),
       ("$...$", re.compile(r"\$[^$\n]+\$"))]
STATE = """() => ({
  markdown: [...document.querySelectorAll('.jp-MarkdownCell')].map(e => e.innerText)
              .filter(t => t.trim()),
  rendered: document.querySelectorAll('.jp-MarkdownCell').length,
  collapsed: document.querySelectorAll('.jp-CodeCell .jp-InputPlaceholder').length,
  openSolutions: [...document.querySelectorAll('.jp-MarkdownCell details')]
                   .filter(d => /Solution/.test(d.innerText) && d.open).length,
  solutions: [...document.querySelectorAll('.jp-MarkdownCell details')]
               .filter(d => /Solution/.test(d.innerText)).length,
})"""


@pytest.fixture(scope="module")
def lab_pages():
    from playwright.sync_api import sync_playwright

    from book.browser import launch

    if chromium() is None:
        pytest.fail("chromium is not installed (.ci/run installs Debian's chromium package)")
    found = {}
    with lab_drag.jupyter_lab() as (base, token, _), sync_playwright() as p:
        browser = launch(p)
        for doc in CHAPTERS:
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            page.goto(f"{base}/lab/tree/{doc}?reset&token={token}", wait_until="load")
            page.locator(".jp-Notebook .jp-Cell").first.wait_for(timeout=120_000)
            expected = _solution_cells(doc)
            page.wait_for_function(
                f"""() => document.querySelectorAll('.jp-CodeCell .jp-InputPlaceholder')
                      .length >= {expected}""", timeout=120_000, polling=500)
            # Lab renders a Markdown cell when it comes into view: scroll through them all
            cells = page.locator(".jp-MarkdownCell")
            for k in range(cells.count()):
                cells.nth(k).scroll_into_view_if_needed()
                page.wait_for_timeout(150)
            page.wait_for_timeout(1000)
            found[doc] = page.evaluate(STATE)
            page.close()
        browser.close()
    return found


def _solution_cells(doc: str) -> int:
    return len(solution_code_cells(jupytext.read(ROOT / doc, fmt="md:myst")))


@pytest.mark.parametrize("doc", CHAPTERS)
def test_no_raw_myst_in_the_rendered_markdown(lab_pages, doc):
    state = lab_pages[doc]
    assert len(state["markdown"]) >= 0.9 * state["rendered"], "Markdown cells not rendered"
    raw = [(name, text[max(0, m.start() - 40):m.end() + 40])
           for text in state["markdown"] for name, pattern in RAW
           for m in [pattern.search(text)] if m]
    assert not raw, f"{doc}: raw MyST in rendered cells (construct, context): {raw[:8]}"


@pytest.mark.parametrize("doc", CHAPTERS)
def test_every_solution_is_collapsed(lab_pages, doc):
    state = lab_pages[doc]
    assert state["solutions"] > 0 and state["openSolutions"] == 0, state
    assert state["collapsed"] >= _solution_cells(doc) > 0, (
        f"{doc}: {state['collapsed']} collapsed code cells for {_solution_cells(doc)} "
        "solution code cells")
