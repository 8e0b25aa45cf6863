"""Every figure of the built book is readable where a reader sees it, and opens at full size.

For each image of a chapter's cell outputs (the figures, drawn through
``flightlib.plotting.show_book_figures``) and of its sweeps (the explorers' frames), Chromium at
1280 x 900 gives the width it is shown at; the PNG's text chunks give the size of its smallest
drawn text [pt] and its dpi. Shown at that width its smallest text is
``pt * dpi / 72 * shown / natural`` CSS px, which must be at least
``flightlib.plotting.MIN_TEXT_PX`` (11). Every figure also has a button that opens it at its
natural size, and the caption numbers it (Fig. N.M).
"""

from __future__ import annotations

import base64
import re
from urllib.parse import urlparse

import pytest

from book.figures import png_text
from flightlib.plotting import MIN_TEXT_PX
from tests.helpers import HTML, PAGES

pytestmark = pytest.mark.browser

CHAPTERS = [d for d in PAGES if d.startswith("chapters/")]

#: every figure image of the article: its source, its shown width, and whether it is a sweep
IMAGES = """() => [...document.querySelectorAll('.bd-article .cell_output img')].map(img => ({
  src: img.getAttribute('src'), shown: img.getBoundingClientRect().width,
  sweep: !!img.closest('div.animation'),
  caption: (img.closest('figure') && img.closest('figure').querySelector('figcaption')
            ? img.closest('figure').querySelector('figcaption').textContent.trim() : null),
  button: !!(img.closest('div.animation') || img).nextElementSibling
          && (img.closest('div.animation') || img).nextElementSibling.classList
             .contains('flightlib-full-open')}))"""


def _png(doc: str, src: str) -> bytes:
    if src.startswith("data:image/png;base64,"):
        return base64.b64decode(src.split(",", 1)[1])
    path = (HTML / doc).parent / urlparse(src).path
    return path.resolve().read_bytes()


@pytest.mark.parametrize("doc", CHAPTERS)
def test_every_figure_is_readable_at_the_column_width(book_page, doc):
    page, _ = book_page(doc)
    images = page.evaluate(IMAGES)
    assert images, f"{doc}: no figures found"
    small, unmarked = [], []
    for k, image in enumerate(images):
        fig = png_text(_png(doc, image["src"]), f"{doc} figure {k + 1}")
        px = fig.shown_px(image["shown"])
        if px is None:
            unmarked.append(fig.where)
        elif px < MIN_TEXT_PX:
            small.append(f"{fig.where}{' (sweep)' if image['sweep'] else ''}: "
                         f"{fig.smallest_pt:g} pt at {fig.dpi:g} dpi, {fig.natural_px} px shown "
                         f"{image['shown']:.0f} px wide: {px:.1f} CSS px")
    assert not unmarked, f"figures without text-size chunks (not drawn through " \
                         f"show_book_figures): {unmarked}"
    assert not small, f"text below {MIN_TEXT_PX:g} CSS px: " + "; ".join(small)


@pytest.mark.parametrize("doc", CHAPTERS)
def test_every_figure_is_numbered_and_opens_at_full_size(book_page, doc):
    page, _ = book_page(doc)
    images = page.evaluate(IMAGES)
    number = doc.split("/")[-1][:2].lstrip("0")
    figures = [im for im in images if not im["sweep"]]
    unnumbered = [k + 1 for k, im in enumerate(figures)
                  if not (im["caption"] and re.match(rf"Fig\. {number}\.\d+", im["caption"]))]
    assert not unnumbered, f"{doc}: figures without a caption 'Fig. {number}.M': {unnumbered}"
    assert all(im["button"] for im in images), f"{doc}: a figure has no full-size button"


def test_the_full_size_view_shows_the_natural_size_and_closes(book_page):
    page, _ = book_page(CHAPTERS[1])
    button = page.locator("button.flightlib-full-open").first
    button.scroll_into_view_if_needed()
    button.click()
    dialog = page.locator("div.flightlib-full.open")
    assert dialog.count() == 1
    natural, shown = page.evaluate("""() => { const i = document.querySelector(
        'div.flightlib-full.open img'); return [i.naturalWidth,
        i.getBoundingClientRect().width]; }""")
    assert natural > 0 and abs(shown - natural) <= 1, (natural, shown)
    assert page.evaluate("document.activeElement.className") == "flightlib-full-close"
    page.keyboard.press("Escape")
    assert page.locator("div.flightlib-full.open").count() == 0
    assert page.evaluate("document.activeElement.className") == "flightlib-full-open"
