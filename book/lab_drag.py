"""Drive the live explorers in a real JupyterLab: the harness of the drag test and benchmark.

One JupyterLab is started on loopback (a token, a scratch settings folder that makes Markdown
open as a jupytext notebook, no windowing), and headless Chromium (:mod:`book.browser`) opens
every chapter with an explorer, one after another, runs all its cells, and drags the explorer's
first slider with the mouse across most of its track in about two seconds. The page itself
timestamps (``performance.now()``) every value the slider takes (noUiSlider's ``slide``
event, fired by the pointer move) and every image that loads in the explorer's figure (the
``load`` event of its ``<img>``; the kernel names the values it drew in a class of the
image, see ``flightlib.explorers.LiveFigure``). :func:`analyse` turns these into, per
explorer:

* distinct frames: images showing distinct values that loaded during the drag;
* frames per second: distinct frames / drag duration;
* lag: for each of those frames, the time from the input event at which the slider took the
  value the frame shows to the frame's load; the median is kept;
* settle: from the release to the first image that shows the released value, in ms, how
  many images of older values arrived after the last input and before it ("late": one is
  the frame already in flight, more mean older values were still drawn), and whether any
  image showing another value came after it (a stale frame replayed);
* kernel figures per draft, read from the explorer's live figure's statistics afterwards:
  CPU seconds (compute, draw, JPEG) and their split into the update, the image and the
  message, wall-clock seconds, and the wait from one draft handed to the comm to the next
  value's arrival.

``tests/test_lab_drag.py`` runs :func:`run_session` and asserts only what a reader would call
broken; ``benchmarks/bench_drag.py`` runs the same session and prints the figures.
"""

from __future__ import annotations

import json
import os
import re
import statistics
import sys
import tempfile
import time
import urllib.error
import urllib.request
from contextlib import contextmanager
from pathlib import Path

from book.browser import launch

ROOT = Path(__file__).resolve().parent.parent
DRAG_S = 2.0          # duration of the drag
MOVE_DT = 1 / 60      # one pointer move per display frame
SETTLE_WAIT_S = 3.0   # how long after the release the page is watched

#: Lab settings the session uses. The default viewer is the one `make lab` sets (jupytext's
#: notebook for Markdown); no windowing, so every cell's widgets stay in the page; no news.
LAB_SETTINGS = {
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {
        "defaultViewers": {"markdown": "Jupytext Notebook", "myst": "Jupytext Notebook"},
        "autosave": False},
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {
        "fetchNews": "false", "checkForUpdates": False},
}

#: The execution prompts of a notebook's code cells in Lab. A collapsed cell (a solution's,
#: whose input and output are hidden) shows a placeholder with a prompt of its own, which never
#: shows an execution count; it is left out.
CODE_PROMPTS = ".jp-CodeCell .jp-InputPrompt:not(.jp-Placeholder-prompt)"

PROBE_JS = """
(box) => {
  const img = box.querySelector('img.widget-image');
  const track = box.querySelector('.noUi-target');
  const probe = {inputs: [], frames: [], down: null, up: null};
  track.noUiSlider.on('slide.probe', (values, handle, unencoded) => {
    probe.inputs.push([performance.now(), unencoded[handle]]);
  });
  const shows = () => {
    const c = [...img.classList].find(k => k.startsWith('flightlib-shows:'));
    return c ? decodeURIComponent(c.slice('flightlib-shows:'.length)) : '';
  };
  const byUrl = new Map();
  new MutationObserver(() => byUrl.set(img.src, shows()))
    .observe(img, {attributes: true, attributeFilter: ['src', 'class']});
  img.addEventListener('load', () => {
    probe.frames.push([performance.now(), byUrl.get(img.src) ?? shows()]);
  });
  window.addEventListener('mousedown', () => { probe.down = performance.now(); }, true);
  window.addEventListener('mouseup', () => { probe.up = performance.now(); }, true);
  window.__dragProbe = probe;
  return true;
}
"""


def chapters_with_explorers(only=None) -> list[tuple[Path, str]]:
    """(chapter, explorer class name) for every chapter that builds an explorer widget.

    ``only``: names (or leading parts of names, e.g. ``"05"``) of the chapters to keep; by
    default the comma-separated list in the environment variable ``DRAG_CHAPTERS``, if set.
    """
    if only is None:
        only = [s for s in os.environ.get("DRAG_CHAPTERS", "").split(",") if s.strip()]
    only = [s.strip() for s in only]
    found = []
    for path in sorted((ROOT / "chapters").glob("*.md")):
        if only and not any(path.stem.startswith(s) for s in only):
            continue
        match = re.search(r"=\s*(\w+Explorer)\(\)", path.read_text())
        if match and ".widget()" in path.read_text():
            found.append((path, match.group(1)))
    if only and not found:
        raise ValueError(f"no chapter with an explorer matches {only}")
    return found


def explorer_class(name: str):
    from flightlib.explorers import all_explorers

    return next(cls for cls in all_explorers() if cls.__name__ == name)


@contextmanager
def jupyter_lab():
    """A JupyterLab on loopback serving the repository, with the settings of LAB_SETTINGS in a
    scratch folder; yields (base url, token, runtime folder, where the kernels' connection
    files are)."""
    from book import tooling

    with tempfile.TemporaryDirectory(prefix="lab-drag-") as tmp:
        tmp = Path(tmp)
        for name, data in LAB_SETTINGS.items():
            target = tmp / "settings" / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(json.dumps(data))
        env = {"JUPYTERLAB_SETTINGS_DIR": str(tmp / "settings"),
               "JUPYTERLAB_WORKSPACES_DIR": str(tmp / "workspaces"),
               "MPLBACKEND": None}   # the kernels draw inline, whatever `make bench` sets
        with tooling.local_jupyter("jupyterlab", env=env, timeout=90) as server:
            yield server


def shutdown_kernels(base: str, token: str) -> None:
    with urllib.request.urlopen(f"{base}/api/kernels?token={token}", timeout=10) as r:
        kernels = json.loads(r.read())
    for k in kernels:
        req = urllib.request.Request(f"{base}/api/kernels/{k['id']}?token={token}",
                                     method="DELETE")
        urllib.request.urlopen(req, timeout=30)


def _matches(value: float, unencoded: float, kind: str) -> bool:
    import math

    if kind == "log":
        return value > 0 and abs(math.log10(value) - unencoded) < 1e-9
    return abs(value - unencoded) <= 1e-9 * max(1.0, abs(value))


def analyse(probe: dict, kind: str, index: int, kernel: dict | None = None) -> dict:
    """Figures of one drag from the page's records (see the module docstring); ``kind`` is
    the dragged control's kind, ``index`` its place in `LiveFigure.caption`, ``kernel`` the
    LiveFigure's stats (``draft_cpu_s``, ``draft_wall_s``, ``wait_s``,
    ``draft_split_s``), if read."""
    from flightlib.explorers import LiveFigure

    kernel = kernel or {}

    def median_ms(name):
        values = kernel.get(name) or []
        return 1e3 * statistics.median(values) if values else float("nan")

    inputs = probe["inputs"]                   # [t, slider units]
    frames = []                                # [t, value of the first control shown]
    for t, title in probe["frames"]:
        first = title.split("; ")[index]
        frames.append((t, float(first.rsplit(" = ", 1)[1])))
    t0 = inputs[0][0] if inputs else probe["down"]
    t_up = probe["up"]
    during = [(t, v) for t, v in frames if t0 <= t <= t_up]
    distinct = len({v for _, v in during})
    lags = []
    for t, v in during:
        # the start of the last run of input events at this value before the frame
        start, prev = None, False
        for ti, u in inputs:
            if ti > t:
                break
            hit = _matches(v, u, kind)
            if hit and not prev:
                start = ti
            prev = hit
        if start is not None:
            lags.append(t - start)
    released = inputs[-1][1] if inputs else None
    settle, stale, before_release = None, False, 0
    if released is not None:
        after = [(t, v) for t, v in frames if t >= inputs[-1][0]]
        for t, v in after:
            if settle is None and _matches(v, released, kind):
                settle = t - t_up
            elif settle is None:
                before_release += 1     # frames of older values still arriving
            elif not _matches(v, released, kind):
                stale = True
    last_ok = bool(frames) and released is not None and _matches(frames[-1][1], released, kind)
    duration = (t_up - t0) / 1e3 if t_up and t0 else float("nan")
    return {
        "inputs": len(inputs), "values": len({u for _, u in inputs}), "distinct": distinct,
        "fps": distinct / duration if duration else float("nan"), "duration_s": duration,
        "lag_ms": statistics.median(lags) if lags else float("nan"),
        "settle_ms": settle, "stale_replay": stale, "last_shows_release": last_ok,
        "update_interval_ms": 1e3 * LiveFigure.settle_s,
        # images of older values between the last input and the released value's first image
        "frames_before_release": before_release,
        "cpu_ms": median_ms("draft_cpu_s"), "kernel_ms": median_ms("draft_wall_s"),
        "wait_ms": median_ms("wait_s"),
        # medians of the draft's CPU parts: update (compute + draw), image (render + JPEG),
        # message (the widget's state sent)
        "split_ms": [1e3 * statistics.median(part)
                     for part in zip(*kernel["draft_split_s"], strict=True)]
        if kernel.get("draft_split_s") else [float("nan")] * 3,
    }


def drag_slider(page, box) -> None:
    track = box.locator(".noUi-target").first
    handle = box.locator(".noUi-handle").first
    tb, hb = track.bounding_box(), handle.bounding_box()
    y = hb["y"] + hb["height"] / 2
    x_start = hb["x"] + hb["width"] / 2
    left = x_start < tb["x"] + tb["width"] / 2
    x_end = tb["x"] + (0.95 if left else 0.05) * tb["width"]
    page.mouse.move(x_start, y)
    page.mouse.down()
    n = int(DRAG_S / MOVE_DT)
    t_start = time.monotonic()
    for k in range(1, n + 1):
        page.mouse.move(x_start + (x_end - x_start) * k / n, y)
        pause = t_start + k * MOVE_DT - time.monotonic()
        if pause > 0:
            time.sleep(pause)
    page.mouse.up()


KERNEL_CPU = """
import json as _json, gc as _gc
from flightlib.explorers import LiveFigure as _LF
_live = [o for o in _gc.get_objects() if isinstance(o, _LF)]
print(_json.dumps({k: getattr(_live[-1].stats, k) for k in ("draft_cpu_s", "draft_wall_s", "wait_s",
                                                     "draft_split_s")}
                  if _live else {}))
"""


def kernel_cpu(base: str, token: str, runtime: Path) -> dict:
    """The chapter's LiveFigure's records of its drafts (CPU and wall-clock seconds of each,
    and the waits between them); ``{}`` if they cannot be read."""
    return kernel_json(base, token, runtime, KERNEL_CPU)


def kernel_json(base: str, token: str, runtime: Path, code: str) -> dict:
    """Run ``code`` (which prints one JSON object) in the session's running kernel through a
    new client connection and return the object; ``{}`` if it cannot be read."""
    import jupyter_client

    with urllib.request.urlopen(f"{base}/api/kernels?token={token}", timeout=10) as r:
        kernels = json.loads(r.read())
    if not kernels:
        return {}
    files = sorted(runtime.rglob(f"kernel-{kernels[0]['id']}.json"))
    if not files:
        return {}
    client = jupyter_client.BlockingKernelClient(connection_file=str(files[0]))
    client.load_connection_file()
    client.start_channels()
    try:
        # a new subscriber misses what the kernel publishes before its iopub subscription is
        # in place (ZeroMQ's slow joiner); wait_for_ready repeats kernel_info until iopub
        # answers, so the execution's output is not lost
        client.wait_for_ready(timeout=60)
        out = []
        client.execute_interactive(code, timeout=60, output_hook=lambda m: out.append(
            m["content"].get("text", "")) if m["msg_type"] == "stream" else None)
        return json.loads("".join(out) or "{}")
    except (RuntimeError, TimeoutError) as exc:
        # these figures are printed by the benchmarks, never asserted: a kernel that does not
        # answer the side channel leaves them unread ("nan") instead of failing the drag
        print(f"kernel records not read: {type(exc).__name__}: {exc}", file=sys.stderr)
        return {}
    finally:
        client.stop_channels()


def run_all(page, attempts: int = 4) -> None:
    """Run > Run All Cells, until the first code cell starts (a click made while the kernel
    or the notebook is still starting can be lost)."""
    for _ in range(attempts):
        page.wait_for_timeout(1000)
        page.locator(".jp-Notebook").first.click(position={"x": 5, "y": 5})
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        try:
            page.wait_for_function(f"""() => [...document.querySelectorAll(
                '{CODE_PROMPTS}')].some(e => /\\[(\\*|\\d+)\\]/.test(
                e.textContent))""", timeout=20_000, polling=250)
            return
        except Exception:  # playwright's TimeoutError: try the menu again
            page.keyboard.press("Escape")
    raise RuntimeError("Run All Cells did not start the notebook")


def run_session(chapters=None, log=print) -> list[dict]:
    """Drive one JupyterLab session over ``chapters`` (default: every chapter with an
    explorer) and return one record per explorer (``analyse`` plus its names)."""
    from playwright.sync_api import sync_playwright

    chapters = chapters_with_explorers() if chapters is None else chapters
    records = []
    with jupyter_lab() as (base, token, runtime), sync_playwright() as p:
        browser = launch(p)
        page = browser.new_page(viewport={"width": 1280, "height": 1000})
        errors: list[str] = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        for path, cls_name in chapters:
            t_open = time.monotonic()
            rel = path.relative_to(ROOT).as_posix()
            page.goto(f"{base}/lab/tree/{rel}?reset&token={token}", wait_until="load")
            page.locator(".jp-Notebook .jp-Cell").first.wait_for(timeout=120_000)
            run_all(page)
            page.wait_for_function(f"""() => {{
                const p = [...document.querySelectorAll('{CODE_PROMPTS}')]
                  .map(e => e.textContent);
                return p.length > 0 && p.every(t => /\\[\\d+\\]/.test(t))
                  && document.querySelector('img.widget-image') !== null; }}""",
                                   timeout=600_000, polling=500)
            t_run = time.monotonic() - t_open
            box = page.locator("img.widget-image").first.locator(
                "xpath=ancestor::div[contains(@class,'widget-vbox')][last()]")
            box.evaluate("(el) => el.scrollIntoView({block: 'start'})")
            page.wait_for_timeout(500)
            box.evaluate(PROBE_JS)
            drag_slider(page, box)
            page.wait_for_timeout(int(1e3 * SETTLE_WAIT_S))
            probe = page.evaluate("window.__dragProbe")
            cls = explorer_class(cls_name)
            control = next(c for c in cls.controls if c.kind != "choice")
            record = analyse(probe, control.kind, cls.controls.index(control),
                             kernel_cpu(base, token, runtime))
            record.update(chapter=path.stem, explorer=cls_name, control=control.name,
                          run_s=t_run, page_errors=list(errors), probe=probe)
            errors.clear()
            records.append(record)
            log(f"{path.stem}: {cls_name}.{control.name}: {record['distinct']} frames, "
                f"{record['fps']:.1f}/s, lag {record['lag_ms']:.0f} ms "
                f"(chapter ran in {t_run:.0f} s)")
            shutdown_kernels(base, token)
        browser.close()
    return records
