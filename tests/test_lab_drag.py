"""The live explorers in a real JupyterLab follow a mouse drag and settle on the released value.

One JupyterLab session (started on loopback by `benchmarks/bench_drag.py`, which ``make bench``
also runs to print the speed figures) opens every chapter with an explorer as a jupytext
notebook, runs all its cells and drags the explorer's first slider for about two seconds.
Frame rate and lag are never asserted here (the machine may be shared); what is asserted is
what a reader would call broken: no frame at all during a drag, an image that never shows the
released value, an image of an older value arriving after the released one (a stale-frame
replay), or the released value shown later than one update after the last input: at most
one image of an older value (the frame already in flight, since the page keeps one update in
flight and the kernel draws each value it receives at once) may come before it. A kernel that
worked through a queue of stale values first would show several. The bound is a count of
frames, not a time, so a loaded machine slows the drag without failing it.
"""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
pytestmark = [pytest.mark.lab, pytest.mark.server]


def _bench_drag():
    spec = importlib.util.spec_from_file_location("bench_drag",
                                                  ROOT / "benchmarks" / "bench_drag.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def drags():
    bench = _bench_drag()
    if not Path(bench.CHROMIUM).exists():
        pytest.fail("chromium is not installed (.ci/run installs Debian's chromium package)")
    records = bench.run_session(log=lambda line: None)
    print("\n" + bench.table(records))
    return {r["chapter"]: r for r in records}


CHAPTERS = [path.stem for path, _ in _bench_drag().chapters_with_explorers()]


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
    assert r["settled_in_time"], (
        f"{chapter}: {r['frames_before_release']} images of older values came after the last "
        f"input, before the released value's ({r['settle_ms']:.0f} ms after the release)")
