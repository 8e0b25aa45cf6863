"""The live explorers in a real JupyterLab follow a mouse drag and settle on the released value.

One JupyterLab session (`book.lab_drag.run_session`, which `benchmarks/bench_drag.py` also runs
for ``make bench`` to print the speed figures) opens every chapter with an explorer as a jupytext
notebook, runs all its cells and drags the explorer's first slider for about two seconds.
Frame rate, lag and how soon the released value shows are never asserted here (the machine may
be shared; `benchmarks/bench_drag.py` prints them, with the number of older frames that still
arrived after the last input); what is asserted is what a reader would call broken: no frame
at all during a drag, an image that never shows the released value, or an image of an older
value arriving after the released one (a stale-frame replay).
"""

import pytest

from book import lab_drag
from book.browser import chromium

pytestmark = [pytest.mark.lab, pytest.mark.server]


@pytest.fixture(scope="module")
def drags():
    if chromium() is None:
        pytest.fail("chromium is not installed (.ci/run installs Debian's chromium package)")
    records = lab_drag.run_session(log=lambda line: None)
    return {r["chapter"]: r for r in records}


CHAPTERS = [path.stem for path, _ in lab_drag.chapters_with_explorers()]


def test_every_explorer_chapter_is_driven(drags):
    assert sorted(drags) == sorted(CHAPTERS)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_drag_shows_frames_and_settles_on_the_release(drags, chapter):
    r = drags[chapter]
    assert not r["page_errors"], f"{chapter}: JavaScript errors {r['page_errors'][:3]}"
    assert r["inputs"] > 1, f"{chapter}: the drag moved the slider {r['inputs']} time(s)"
    assert r["distinct"] >= 1, f"{chapter}: {r['explorer']} showed no frame during the drag"
    assert r["settle_ms"] is not None and r["last_shows_release"], (
        f"{chapter}: {r['explorer']}'s image never showed the released value")
    assert not r["stale_replay"], (
        f"{chapter}: an image of an older value came after the released one")
