"""The built HTML book in a real browser (headless Debian chromium, driven by playwright).

Run by ``make test`` after ``make book`` (``make browser``): every page of the table of contents
is served on loopback and opened once (conftest's ``book_page``, shared with the accessibility
and launch-link tests); the test asserts that no JavaScript error occurs and no request
leaves the machine, that all math is typeset, that every figure loads, that the navigation
reaches every chapter, and that each static explorer sweep responds to its slider. With
``FLIGHTLIB_SCREENSHOTS=1`` a full-page screenshot of every page is saved to
``build/screenshots/`` (off by default: rendering the long pages whole is most of this test's
time).
"""

from __future__ import annotations

import os
import re

import pytest

from tests.helpers import BUILD, PAGES, ROOT

SHOTS = BUILD / "screenshots"
pytestmark = pytest.mark.browser


@pytest.mark.parametrize("doc", PAGES)
def test_page(book_page, doc):
    page, problems = book_page(doc)
    # every math element typeset (MathJax 3 puts an mjx-container in each)
    untypeset = page.evaluate("""Array.from(document.querySelectorAll('.math'))
        .filter(el => !el.querySelector('mjx-container')).length""")
    assert untypeset == 0, f"{doc}: {untypeset} math element(s) not typeset"
    # every figure loaded (scroll through the page so lazy images load, then back)
    page.evaluate("window.scrollTo(0, document.body.scrollHeight)")
    page.wait_for_timeout(200)
    broken = page.evaluate("""Array.from(document.images)
        .filter(img => !(img.complete && img.naturalWidth > 0)).map(img => img.src)""")
    page.evaluate("window.scrollTo(0, 0)")
    assert not broken, f"{doc}: images that did not load: {broken[:3]}"
    if os.environ.get("FLIGHTLIB_SCREENSHOTS"):
        SHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SHOTS / f"{doc.replace('/', '_')}.png"), full_page=True)
    assert not problems, f"{doc}: " + "; ".join(problems[:5])


def test_navigation_reaches_every_chapter(book_page):
    page, problems = book_page(PAGES[0])
    hrefs = page.evaluate("""Array.from(document.querySelectorAll('nav.bd-links a'))
        .map(a => a.href)""")
    for doc in PAGES[1:]:
        matches = [h for h in hrefs if h.split("#")[0].endswith(f"{doc}.html")]
        assert matches, f"the sidebar of the front page has no link to {doc}"
        # test_page renders every page; here the link must lead to a page with a title
        answer = page.request.get(matches[0])
        assert answer.ok, f"the sidebar's link to {doc} answered {answer.status}"
        assert re.search(r"<title>[^<]+</title>", answer.text()), f"{doc} has no title"
    assert not problems, "; ".join(problems[:5])


def move_sweep(page, k: int) -> int:
    """Move the ``k``-th static sweep's slider to a frame other than the one it shows (the last
    frame, or the first if it is on the last), as a reader's input would; return that frame."""
    slider = page.locator("div.animation input[type=range]").nth(k)
    last = int(slider.get_attribute("max"))
    target = 0 if int(slider.input_value()) == last else last
    slider.evaluate(f"(el) => {{ el.value = {target}; el.dispatchEvent(new Event('input')); }}")
    page.wait_for_timeout(100)
    return target


@pytest.mark.parametrize("doc", [d for d in PAGES if d.startswith("chapters/")])
def test_static_sweeps_respond_to_their_slider(book_page, doc):
    page, _ = book_page(doc)
    count = page.locator("div.animation input[type=range]").count()
    if ".sweep(" in (ROOT / f"{doc}.md").read_text():
        assert count >= 1, f"{doc} calls sweep() but the page shows no animation slider"
    for k in range(count):
        image = page.locator("div.animation").nth(k).locator("img").first
        before = image.get_attribute("src")
        move_sweep(page, k)
        assert image.get_attribute("src") != before, (
            f"{doc}: moving sweep slider {k} did not change the frame")
