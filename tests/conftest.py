"""Shared fixtures and settings of the tests (the constants they share are in ``tests.helpers``).

The built book's fixtures for the browser tests live here: ``site`` serves
``build/_build/html`` on loopback, ``browser`` is one headless Chromium for the session, and
``book_page(doc)`` opens a page of the book once per session and hands the same loaded page to
every test that reads it (axe, the MathML count, typesetting and images, the launch links), so a
heavy chapter is loaded and typeset once rather than once per test.

Hypothesis runs derandomized (the same examples on every run and machine) so that CI is
deterministic; its example database is kept out of the repository.
"""

import functools
import http.server
import threading

import pytest
from hypothesis import HealthCheck, settings

from book.browser import launch
from tests.helpers import HTML, PAGE_TIMEOUT_MS, WIND_H


@pytest.fixture(scope="session")
def wind_truth():
    """The truth shaping filter, its exact covariance and variance on `WIND_H`."""
    from flightlib import wind_models as wm

    f = wm.truth_filter()
    return f, wm.filter_covariance(f, WIND_H), wm.filter_variance(f, WIND_H)


def pytest_collection_modifyitems(items):
    """Run the axe tests after every other test (a stable sort keeps the rest in order).

    They share ``book_page`` with tests that assert the page made no failed or outside request,
    and axe-core's CSSOM preload makes a request of its own: it resolves the theme's
    ``@import "../basic.css"`` (in ``_static/styles/theme.css``) against the page rather than
    the stylesheet and asks for ``/basic.css``, a 404 that those tests would count as the book's.
    """
    items.sort(key=lambda item: item.get_closest_marker("axe") is not None)


settings.register_profile("flightlib", derandomize=True, deadline=None, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("flightlib")


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep pytest's output clean
        pass


@pytest.fixture(scope="session")
def site():
    """The built book served on loopback; its base URL."""
    if not (HTML / "index.html").exists():
        pytest.fail(f"no built book at {HTML}: run `make book` first (make test does)")
    handler = functools.partial(_QuietHandler, directory=str(HTML))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="session")
def browser():
    """One headless Chromium (Debian's, driven by playwright) for the session."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        try:
            b = launch(p)
        except RuntimeError as exc:
            pytest.fail(f"{exc} (README.md, What a machine needs)")
        yield b
        b.close()


def open_page(browser, url):
    """Open ``url`` in a new page and wait until MathJax has typeset it.

    Returns ``(page, problems)``: ``problems`` collects, for as long as the page lives, every
    JavaScript error, console error, failed request, HTTP error and request that leaves the
    machine.
    """
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.set_default_timeout(PAGE_TIMEOUT_MS)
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


@pytest.fixture(scope="session")
def book_page(site, browser):
    """``book_page(doc)``: the page ``doc`` of the book, opened once per session and shared.

    Tests that read a shared page must leave it as they found it, or (like the sweep tests)
    not depend on the state another test left.
    """
    pages: dict[str, tuple] = {}

    def get(doc: str):
        if doc not in pages:
            pages[doc] = open_page(browser, f"{site}/{doc}.html")
        return pages[doc]

    yield get
    for page, _ in pages.values():
        page.close()
