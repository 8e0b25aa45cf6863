"""The built HTML book in a real browser (headless Debian chromium, driven by playwright).

Run by ``make test`` after ``make book`` (``make browser``): every page of the table of contents
is served on loopback and opened; the test asserts that no JavaScript error occurs and no request
leaves the machine, that all math is typeset, that every figure loads, that the navigation
reaches every chapter, and that each static explorer sweep responds to its slider. With
``FLIGHTLIB_SCREENSHOTS=1`` a full-page screenshot of every page is saved to
``build/screenshots/`` (off by default: rendering the long pages whole is most of this test's
time).
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import threading
from pathlib import Path

import pytest

from book.tooling import chromium
from tests.conftest import BUILD, ROOT, TOC

HTML = Path(os.environ.get("FLIGHTLIB_BOOK_HTML", BUILD / "_build" / "html"))
SHOTS = BUILD / "screenshots"
CHROMIUM = chromium() or "/usr/bin/chromium"
pytestmark = pytest.mark.browser
#: The pages of the table of contents (root and chapters; sections are parts of their pages).
PAGES = [TOC["root"], *(entry["file"] for part in TOC.get("parts", [])
                        for entry in part.get("chapters", []))]


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep pytest's output clean
        pass


@pytest.fixture(scope="module")
def site():
    if not (HTML / "index.html").exists():
        pytest.fail(f"no built book at {HTML}: run `make book` first (make test does)")
    handler = functools.partial(_QuietHandler, directory=str(HTML))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        pytest.fail("Chromium is not installed: `apt-get install chromium` on Debian/Ubuntu "
                    "(README.md, What a machine needs)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--disable-gpu", "--disable-background-networking",
            "--disable-component-update", "--no-first-run", "--disable-sync"])
        yield b
        b.close()


def _open(browser, url):
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    problems: list[str] = []
    page.on("pageerror", lambda exc: problems.append(f"JavaScript error: {exc}"))
    page.on("console", lambda msg: problems.append(f"console error: {msg.text}")
            if msg.type == "error" else None)
    page.on("request", lambda req: problems.append(f"request off the machine: {req.url}")
            if not req.url.startswith(("http://127.0.0.1", "data:", "blob:")) else None)
    page.on("requestfailed", lambda req: problems.append(f"failed request: {req.url}"))
    page.on("response", lambda resp: problems.append(f"HTTP {resp.status}: {resp.url}")
            if resp.status >= 400 else None)
    response = page.goto(url, wait_until="load")
    assert response is not None and response.ok, f"{url} answered {response and response.status}"
    # MathJax typesets asynchronously; wait for it where the page loads it
    page.wait_for_function("!window.MathJax || (MathJax.startup && MathJax.startup.promise)")
    page.evaluate("window.MathJax ? MathJax.startup.promise : null")
    return page, problems


@pytest.mark.parametrize("doc", PAGES)
def test_page(site, browser, doc):
    page, problems = _open(browser, f"{site}/{doc}.html")
    try:
        # every math element typeset (MathJax 3 puts an mjx-container in each)
        untypeset = page.evaluate("""Array.from(document.querySelectorAll('.math'))
            .filter(el => !el.querySelector('mjx-container')).length""")
        assert untypeset == 0, f"{doc}: {untypeset} math element(s) not typeset"
        # every figure loaded (scroll through the page so lazy images load)
        page.evaluate("window.scrollTo(0, document.body.scrollHeight)")
        page.wait_for_timeout(200)
        broken = page.evaluate("""Array.from(document.images)
            .filter(img => !(img.complete && img.naturalWidth > 0)).map(img => img.src)""")
        assert not broken, f"{doc}: images that did not load: {broken[:3]}"
        if os.environ.get("FLIGHTLIB_SCREENSHOTS"):
            SHOTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(SHOTS / f"{doc.replace('/', '_')}.png"), full_page=True)
        assert not problems, f"{doc}: " + "; ".join(problems[:5])
    finally:
        page.close()


def test_navigation_reaches_every_chapter(site, browser):
    page, problems = _open(browser, f"{site}/{PAGES[0]}.html")
    try:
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
    finally:
        page.close()


@pytest.mark.parametrize("doc", [d for d in PAGES if d.startswith("chapters/")])
def test_static_sweeps_respond_to_their_slider(site, browser, doc):
    page, _ = _open(browser, f"{site}/{doc}.html")
    try:
        sliders = page.locator("div.animation input[type=range]")
        count = sliders.count()
        text = (ROOT / f"{doc}.md").read_text()
        if ".sweep(" in text:
            assert count >= 1, f"{doc} calls sweep() but the page shows no animation slider"
        for k in range(count):
            slider = sliders.nth(k)
            image = page.locator("div.animation").nth(k).locator("img").first
            before = image.get_attribute("src")
            last = int(slider.get_attribute("max"))
            slider.evaluate(
                f"(el) => {{ el.value = {last}; el.dispatchEvent(new Event('input')); }}")
            page.wait_for_timeout(100)
            after = image.get_attribute("src")
            assert after != before, f"{doc}: moving sweep slider {k} did not change the frame"
    finally:
        page.close()
