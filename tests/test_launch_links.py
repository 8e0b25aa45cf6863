"""Every chapter page of the built book launches that chapter live (Binder, a JupyterHub, Thebe).

Run after ``make book`` with the other browser tests: each chapter page is the one conftest's
``book_page`` opened for them (served on loopback, headless Chromium). Its launch menu must link
to Binder and to the hub (an nbgitpuller link) with the repository, branch and file path of that
chapter, as set in ``book/_config.yml`` (``repository`` and ``launch_buttons``), and carry the
Thebe button with its configuration. Thebe's JavaScript comes from off the machine, so it must
be requested only once the reader clicks "Live Code": the page itself loads nothing from outside
(test_browser.py's rule).
"""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

import pytest
import yaml

from tests.helpers import PAGES, ROOT

CONFIG = yaml.safe_load((ROOT / "book" / "_config.yml").read_text())
REPOSITORY = CONFIG["repository"]["url"].rstrip("/")
BRANCH = CONFIG["repository"]["branch"]
BINDERHUB = CONFIG["launch_buttons"]["binderhub_url"].rstrip("/")
JUPYTERHUB = CONFIG["launch_buttons"]["jupyterhub_url"].rstrip("/")
CHAPTERS = [doc for doc in PAGES if doc.startswith("chapters/")]
pytestmark = pytest.mark.browser


def test_config_sets_both_launch_targets():
    assert REPOSITORY.startswith("https://github.com/"), "Binder and Thebe need a GitHub address"
    assert BINDERHUB and JUPYTERHUB and CONFIG["launch_buttons"]["thebe"] is True
    assert CONFIG["launch_buttons"]["notebook_interface"] == "jupyterlab"
    assert CHAPTERS, "no chapters in _toc.yml"


def _links(page) -> list[str]:
    return page.evaluate("Array.from(document.querySelectorAll('a[href]')).map(a => a.href)")


@pytest.mark.parametrize("doc", CHAPTERS)
def test_chapter_page_launches_its_chapter(book_page, doc):
    source = f"{doc}.md"
    assert (ROOT / source).exists(), f"{source} is not in the repository"
    org, repo = REPOSITORY.removeprefix("https://github.com/").split("/")[:2]
    page, problems = book_page(doc)
    links = _links(page)
    binder = f"{BINDERHUB}/v2/gh/{org}/{repo}/{BRANCH}?urlpath=lab/tree/{source}"
    assert binder in links, f"{doc}: no Binder link {binder}; launch links: " + str(
        [h for h in links if "urlpath" in h])

    hub = [h for h in links if h.startswith(f"{JUPYTERHUB}/hub/user-redirect/git-pull?")]
    assert len(hub) == 1, f"{doc}: expected one nbgitpuller link to {JUPYTERHUB}: {hub}"
    query = parse_qs(urlsplit(hub[0]).query)
    # nbgitpuller clones into a folder named after the repository, then opens the file
    assert query == {"repo": [REPOSITORY], "branch": [BRANCH],
                     "urlpath": [f"lab/tree/{repo}/{source}"]}, f"{doc}: {query}"

    live = page.locator("button[onclick='initThebeSBT()']")
    assert live.count() == 1, f"{doc}: no Live Code (Thebe) button"
    config = page.evaluate(
        "document.querySelector('script[type=\"text/x-thebe-config\"]')?.textContent")
    assert config and f'repo: "{org}/{repo}"' in config and f'ref: "{BRANCH}"' in config, (
        f"{doc}: Thebe configuration does not name the repository: {config}")
    cells = page.locator("div.cell pre").count()
    assert cells > 0, f"{doc}: no code cells for Thebe to make live"
    assert not problems, f"{doc}: " + "; ".join(problems[:5])


def test_thebe_is_fetched_only_on_click(site, browser):
    page = browser.new_page()
    outside: list[str] = []

    def block(route):  # nothing leaves the machine: record and refuse
        outside.append(route.request.url)
        route.abort()

    page.route(lambda url: not url.startswith(("http://127.0.0.1", "data:", "blob:")), block)
    try:
        page.goto(f"{site}/{CHAPTERS[0]}.html", wait_until="load")
        page.wait_for_timeout(500)
        assert outside == [], f"requests off the machine before any click: {outside}"
        page.evaluate("initThebeSBT()")  # what the Live Code button runs
        page.wait_for_timeout(1000)
        assert any("thebe" in url for url in outside), (
            f"clicking Live Code did not request Thebe: {outside}")
    finally:
        page.close()
