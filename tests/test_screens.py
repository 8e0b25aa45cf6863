"""The book on a phone and on a desktop: the menu button works, nothing is cut at the right edge.

At 390 x 844 (a phone) the header's menu button must open the contents drawer with the chapter
links in view; at 1280 x 800 (a desktop) it must hide the sidebar and show it again. At both
widths no element of a chapter's article may reach past the right edge of the window unless it
sits inside a box that scrolls sideways (wide equations and tables do; see
``book/_ext/static/flightlib-screen.css``).
"""

from __future__ import annotations

import pytest

from tests.helpers import PAGE_TIMEOUT_MS, PAGES

pytestmark = pytest.mark.browser

PHONE = {"width": 390, "height": 844}
DESKTOP = {"width": 1280, "height": 800}
CHAPTERS = [d for d in PAGES if d.startswith("chapters/")]

#: Elements of the article whose right edge is past the window and that no sideways-scrolling
#: box holds: "tag.class right=px".
CLIPPED = """() => {
  const W = document.documentElement.clientWidth;
  const out = [];
  for (const el of document.querySelectorAll('.bd-article *')) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0 || r.right <= W + 1) continue;
    let p = el.parentElement, boxed = false;
    while (p && p !== document.body) {
      const s = getComputedStyle(p);
      if (['auto', 'scroll'].includes(s.overflowX)) { boxed = true; break; }
      p = p.parentElement;
    }
    if (!boxed) out.push(el.tagName.toLowerCase() + '.' + String(el.className).slice(0, 40)
                         + ' right=' + Math.round(r.right));
  }
  return out;
}"""
#: Links to the chapters in the primary sidebar (or the drawer it moves into on a phone) that
#: are within the window and visible.
VISIBLE_CHAPTER_LINKS = """() => [...document.querySelectorAll(
    '#pst-primary-sidebar a, #pst-primary-sidebar-modal a')].filter(a => {
  const r = a.getBoundingClientRect();
  return a.href.includes('/chapters/') && r.width > 0 && r.left >= 0
         && r.right <= innerWidth && r.top >= 0 && r.bottom <= innerHeight
         && getComputedStyle(a).visibility !== 'hidden';
}).length"""


def _open(browser, site, doc, viewport, touch=False):
    page = browser.new_context(viewport=viewport, has_touch=touch).new_page()
    page.set_default_timeout(PAGE_TIMEOUT_MS)
    page.goto(f"{site}/{doc}.html", wait_until="load")
    page.wait_for_function("!window.MathJax || (MathJax.startup && MathJax.startup.promise)")
    page.evaluate("window.MathJax ? MathJax.startup.promise : null")
    return page


def test_the_menu_button_opens_the_contents_on_a_phone(browser, site):
    page = _open(browser, site, CHAPTERS[0], PHONE, touch=True)
    try:
        assert page.evaluate(VISIBLE_CHAPTER_LINKS) == 0, "the contents show before the tap"
        page.locator(".primary-toggle:visible").first.tap()
        page.wait_for_timeout(500)
        shown = page.evaluate(VISIBLE_CHAPTER_LINKS)
        assert shown >= len(CHAPTERS) - 1, f"after the tap, {shown} chapter links in view"
    finally:
        page.context.close()


def test_the_menu_button_toggles_the_sidebar_on_a_desktop(browser, site):
    page = _open(browser, site, CHAPTERS[0], DESKTOP)
    try:
        before = page.evaluate(VISIBLE_CHAPTER_LINKS)
        assert before >= len(CHAPTERS) - 1
        button = page.locator(".primary-toggle:visible").first
        button.click()
        page.wait_for_timeout(500)
        assert page.evaluate(VISIBLE_CHAPTER_LINKS) == 0, "the sidebar did not collapse"
        button.click()
        page.wait_for_timeout(500)
        assert page.evaluate(VISIBLE_CHAPTER_LINKS) == before, "the sidebar did not come back"
    finally:
        page.context.close()


@pytest.mark.parametrize("viewport", [PHONE, DESKTOP], ids=["390px", "1280px"])
@pytest.mark.parametrize("doc", CHAPTERS + ["book/ledger"])
def test_nothing_is_cut_at_the_right_edge(browser, site, doc, viewport):
    page = _open(browser, site, doc, viewport)
    try:
        clipped = page.evaluate(CLIPPED)
    finally:
        page.context.close()
    assert not clipped, f"{doc} at {viewport['width']} px: {len(clipped)} elements cut: " \
        + "; ".join(clipped[:6])
