"""The book on a phone and on a desktop: the menu button works, nothing is cut at the right edge.

At 390 x 844 (a phone) the header's menu button must open the contents drawer with the chapter
links in view; at 1280 x 800 (a desktop) it must hide the sidebar and show it again. At both
widths no element of a chapter's article may reach past the right edge of the window unless it
sits inside a box that scrolls sideways (wide equations and tables do; see
``book/_ext/static/flightlib-screen.css``).
"""

from __future__ import annotations

import pytest

from tests.helpers import PAGES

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


DESKTOP_PAGE = {"width": 1280, "height": 900}   # conftest's book_page opens pages at this size


def _at(page, viewport):
    """Resize the shared page (the layout follows; nothing is reloaded)."""
    page.set_viewport_size(viewport)
    page.wait_for_timeout(300)


def test_the_menu_button_opens_the_contents_on_a_phone(book_page):
    page, _ = book_page(CHAPTERS[0])
    try:
        _at(page, PHONE)
        assert page.evaluate(VISIBLE_CHAPTER_LINKS) == 0, "the contents show before the tap"
        page.locator(".primary-toggle:visible").first.click()
        page.wait_for_timeout(500)
        shown = page.evaluate(VISIBLE_CHAPTER_LINKS)
        assert shown >= len(CHAPTERS) - 1, f"after the tap, {shown} chapter links in view"
    finally:
        page.keyboard.press("Escape")          # the drawer is a dialog: Escape closes it
        _at(page, DESKTOP_PAGE)


def test_the_menu_button_toggles_the_sidebar_on_a_desktop(book_page):
    page, _ = book_page(CHAPTERS[0])
    _at(page, DESKTOP)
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
        _at(page, DESKTOP_PAGE)


def _at_both_widths(page, script) -> dict:
    """``{width: what script returns}`` at the phone's and the desktop's width."""
    found = {}
    try:
        for viewport in (PHONE, DESKTOP):
            _at(page, viewport)
            found[viewport["width"]] = page.evaluate(script)
    finally:
        _at(page, DESKTOP_PAGE)
    return found


@pytest.mark.parametrize("doc", CHAPTERS + ["book/ledger"])
def test_nothing_is_cut_at_the_right_edge(book_page, doc):
    page, _ = book_page(doc)
    for width, clipped in _at_both_widths(page, CLIPPED).items():
        assert not clipped, f"{doc} at {width} px: {len(clipped)} elements cut: " \
            + "; ".join(clipped[:6])


#: Tables of the article wider than the column, and whether each sits in a box that scrolls
#: sideways and shows that it does (the shadow at the hidden edge: a gradient background).
WIDE_TABLES = """() => {
  const column = document.querySelector('.bd-article').getBoundingClientRect().width;
  const out = [];
  for (const table of document.querySelectorAll('.bd-article table')) {
    if (table.scrollWidth <= column + 1) continue;
    let p = table.parentElement, box = null;
    while (p && !p.classList.contains('bd-article')) {
      if (['auto', 'scroll'].includes(getComputedStyle(p).overflowX)) { box = p; break; }
      p = p.parentElement;
    }
    out.push({width: table.scrollWidth, boxed: !!box && box.clientWidth <= column + 1,
              cue: !!box && getComputedStyle(box).backgroundImage.includes('gradient'),
              text: table.textContent.trim().slice(0, 40)});
  }
  return out;
}"""


@pytest.mark.parametrize("doc", CHAPTERS + ["book/ledger", "book/notation"])
def test_a_table_wider_than_its_column_scrolls_in_a_box_with_a_cue(book_page, doc):
    page, _ = book_page(doc)
    for width, tables in _at_both_widths(page, WIDE_TABLES).items():
        bad = [t for t in tables if not (t["boxed"] and t["cue"])]
        assert not bad, f"{doc} at {width} px: tables wider than the column without a " \
                        f"scroll box and its cue: {bad}"
