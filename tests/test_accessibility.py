"""Accessibility of the built book: axe-core in headless Chromium, text alternatives, MathML.

Run after ``make book`` (``make a11y``, and ``make test``'s browser stage). Each page of the
table of contents is served and opened once (conftest's ``book_page``, the page the browser test
reads), and axe-core (shipped inside the pinned ``axe-playwright-python`` package, nothing
downloaded) checks it against the WCAG 2.0 and 2.1 level A and AA rules: no violation of impact
"serious" or "critical" is allowed. Colour contrast is checked on one element of each style
among code tokens, equation glyphs and table cells (see ``MARK_CONTRAST_TWINS``) and on every
other element. The results of every page are written to ``build/accessibility/``. Further tests:
every figure of every chapter has a text alternative that says something (not empty, not a file
name: myst-nb falls back to the file name when a cell sets no ``mystnb: image: alt:``); every
equation carries MathJax's assistive MathML, the copy screen readers read; the static sweeps'
alternative text follows the frame shown.
"""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser

import pytest

from tests.helpers import BUILD, HTML, PAGES, ROOT
from tests.test_browser import move_sweep

pytestmark = pytest.mark.browser

WCAG_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
BLOCKING = {"serious", "critical"}
RESULTS = BUILD / "accessibility"
CHAPTERS = [d for d in PAGES if d.startswith("chapters/")]

#: an alternative text that is only a file name or path, e.g. "../_images/3f2a...c1.png"
FILE_NAME = re.compile(r"^\S*\.(png|jpe?g|gif|svg|webp)$", re.IGNORECASE)


#: Marks the twins of highlighted code tokens, typeset equations and table cells for the
#: colour-contrast rule. A chapter page has some 27 000 such elements (pygments' token spans,
#: MathJax's glyph boxes) in about 200 distinct styles, and checking each one took three quarters
#: of axe's time; the ledger's table has 1 800 cells and rows in 11 keys of those below (its
#: contrast check took 4.6 s, now 0.8 s). WCAG's contrast ratio depends only on the text's colour,
#: its background, its size and weight (large text has a lower threshold), and on what fades it
#: (opacity, text shadow); an element whose key of exactly these, and tag, was seen before on the
#: page is marked, and axe checks one element of each key. Every other element of the page, and
#: every other rule on every element, is checked as before.
#: ``test_contrast_sample_still_sees_one_bad_token`` shows that a single badly coloured token or
#: table cell among its twins is still found.
MARK_CONTRAST_TWINS = """() => {
  const key = (el) => {
    const s = getComputedStyle(el);
    let background = 'none', opacity = 1;
    for (let e = el; e; e = e.parentElement) {
      const t = getComputedStyle(e);
      opacity *= parseFloat(t.opacity);
      if (background === 'none' && t.backgroundImage !== 'none') background = t.backgroundImage;
      if (background === 'none' && t.backgroundColor !== 'rgba(0, 0, 0, 0)')
        background = t.backgroundColor;
    }
    return [el.tagName, s.color, background, s.fontSize, s.fontWeight, opacity,
            s.textShadow].join('|');
  };
  const seen = new Set();
  let twins = 0;
  for (const el of document.querySelectorAll(
      'div.highlight *, mjx-container, mjx-container *, table *')) {
    const k = key(el);
    if (seen.has(k)) { el.setAttribute('data-contrast-twin', ''); twins++; } else seen.add(k);
  }
  return [seen.size, twins];
}"""


def _axe(page) -> dict:
    from axe_playwright_python.sync_playwright import Axe

    axe = Axe()
    page.evaluate(axe.axe_script)
    page.evaluate(MARK_CONTRAST_TWINS)
    page.evaluate("axe.configure({rules: [{id: 'color-contrast', "
                  "selector: '*:not([data-contrast-twin])'}]})")
    options = {"runOnly": {"type": "tag", "values": WCAG_TAGS}, "resultTypes": ["violations"]}
    return page.evaluate("options => axe.run(document, options)", options)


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


def test_contrast_sample_still_sees_one_bad_token(browser):
    """One pale token among 400 token spans of one style in a code block, one pale cell among
    200 table cells of one style, and one pale equation: the sampled colour-contrast rule
    reports the three, and nothing else."""
    tokens = '<span class="n">value</span> <span class="o">=</span>\n' * 100
    rows = "<tr><td>cell</td></tr>" * 200
    page = browser.new_page()
    try:
        page.set_content(f"""<!doctype html><html lang="en"><head><title>t</title></head>
            <body style="background:#fff"><main><div class="highlight"><pre>{tokens}
            <span class="n" id="pale" style="color:#d0d0d0">pale_name</span>\n{tokens}</pre>
            </div><p>text <mjx-container id="math" style="color:#d0d0d0">pale maths
            </mjx-container></p><table><tbody>{rows}<tr><td id="pale-cell"
            style="color:#d0d0d0">pale cell</td></tr></tbody></table></main></body></html>""")
        response = _axe(page)
        twins = page.evaluate("""['div.highlight', 'table'].map(s =>
            document.querySelectorAll(s + ' [data-contrast-twin]').length)""")
    finally:
        page.close()
    # the 400 token spans share one style (the page has no pygments stylesheet): 399 twins;
    # of the 201 rows 200 are twins, and of the 201 cells 199 (the pale one has its own key)
    assert twins == [399, 399], f"{twins} elements marked as twins, expected [399, 399]"
    flagged = [node["target"] for v in response["violations"] if v["id"] == "color-contrast"
               for node in v["nodes"]]
    assert sorted(flagged) == [["#math"], ["#pale"], ["#pale-cell"]], flagged
