"""Accessibility of the built book: axe-core in headless Chromium, text alternatives, MathML.

Run after ``make book`` (``make a11y``, and ``make test``'s browser stage). Each page of the
table of contents is served and opened once (conftest's ``book_page``, the page the browser
test reads), and
axe-core (shipped inside the pinned ``axe-playwright-python`` package, nothing downloaded)
checks it against the WCAG 2.0 and 2.1 level A and AA rules: no violation of impact
"serious" or "critical" is allowed. The results of every page are written to
``build/accessibility/``. Further tests: every figure of every chapter has a text alternative
that says something (not empty, not a file name: myst-nb falls back to the file name when a
cell sets no ``mystnb: image: alt:``); every equation carries MathJax's assistive MathML, the
copy screen readers read; the static sweeps' alternative text follows the frame shown.
"""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser

import pytest

from tests.conftest import BUILD, HTML, PAGES, ROOT
from tests.test_browser import move_sweep

pytestmark = pytest.mark.browser

WCAG_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
BLOCKING = {"serious", "critical"}
RESULTS = BUILD / "accessibility"
CHAPTERS = [d for d in PAGES if d.startswith("chapters/")]

#: an alternative text that is only a file name or path, e.g. "../_images/3f2a...c1.png"
FILE_NAME = re.compile(r"^\S*\.(png|jpe?g|gif|svg|webp)$", re.IGNORECASE)


def _axe(page) -> dict:
    from axe_playwright_python.sync_playwright import Axe

    options = {"runOnly": {"type": "tag", "values": WCAG_TAGS}, "resultTypes": ["violations"]}
    return Axe().run(page, options=options).response


@pytest.mark.axe
@pytest.mark.parametrize("doc", PAGES)
def test_no_serious_wcag_violations(book_page, doc):
    page, _ = book_page(doc)
    response = _axe(page)
    violations = [{"id": v["id"], "impact": v["impact"], "help": v["help"],
                   "nodes": [n["html"][:160] for n in v["nodes"]]}
                  for v in response["violations"]]
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{doc.replace('/', '_')}.json").write_text(json.dumps(
        {"axe": response["testEngine"]["version"], "tags": WCAG_TAGS,
         "violations": violations}, indent=1))
    blocking = [v for v in violations if v["impact"] in BLOCKING]
    assert not blocking, f"{doc}: " + "; ".join(
        f"{v['id']} ({v['impact']}, {len(v['nodes'])} element(s)): {v['help']}: "
        f"{v['nodes'][0]}" for v in blocking)


class _Images(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images: list[dict] = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs))


@pytest.mark.parametrize("doc", CHAPTERS)
def test_every_figure_has_a_real_text_alternative(doc):
    path = HTML / f"{doc}.html"
    if not path.exists():
        pytest.fail(f"no built page {path}: run `make book` first")
    parser = _Images()
    parser.feed(path.read_text(encoding="utf-8"))
    figures = [img for img in parser.images if "_images/" in img.get("src", "")
               or img.get("src", "").startswith("data:image")]
    bad = [img.get("src", "")[:60] for img in figures
           if not (img.get("alt") or "").strip() or FILE_NAME.match(img["alt"].strip())]
    assert figures, f"{doc}: no figure found"
    assert not bad, (f"{doc}: {len(bad)} of {len(figures)} figure(s) have no text alternative "
                     f"or only a file name; set `mystnb: image: alt:` in the cell: {bad[:3]}")


@pytest.mark.parametrize("doc", CHAPTERS)
def test_equations_carry_assistive_mathml(book_page, doc):
    page, _ = book_page(doc)
    counts = page.evaluate("""[document.querySelectorAll('mjx-container').length,
        document.querySelectorAll('mjx-container > mjx-assistive-mml math').length,
        MathJax.startup.document.menu.settings.assistiveMml]""")
    total, assistive, setting = counts
    assert setting is True, f"{doc}: MathJax's assistive MathML is switched off"
    assert total and assistive == total, f"{doc}: {total - assistive} of {total} equations " \
        "have no assistive MathML"


def test_sweep_alternative_follows_the_frame(book_page):
    doc = next(d for d in CHAPTERS if ".sweep(" in (ROOT / f"{d}.md").read_text())
    page, _ = book_page(doc)
    animation = page.locator("div.animation").first
    image, slider = animation.locator("img").first, animation.locator("input[type=range]")
    frames = int(slider.get_attribute("max")) + 1
    shown = int(slider.input_value())
    assert f"frame {shown + 1} of {frames}" in (image.get_attribute("alt") or "")
    assert slider.get_attribute("aria-label")
    target = move_sweep(page, 0)
    assert f"frame {target + 1} of {frames}" in image.get_attribute("alt")
    assert slider.get_attribute("aria-valuetext") != ""
