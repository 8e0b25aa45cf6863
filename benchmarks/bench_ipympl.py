"""The live figure's transport, measured: the explorers' image widget against ipympl's canvas.

The explorers show their live figure as an ``ipywidgets.Image`` whose value is replaced at
every frame (`flightlib.explorers.LiveFigure`). ipympl, matplotlib's widget backend, would be
the other way: its canvas widget sends the pixels that changed (a PNG of the difference) and
the page paints them onto an HTML canvas. This benchmark drags the same explorer both ways in
one real JupyterLab, with everything but the transport the same:

* ``image``: the explorer's own ``widget()`` (blitted draft, JPEG, one message per frame);
* ``ipympl``: the explorer's figure on an ipympl ``Canvas``; a slider change runs the same
  ``update`` and blitted ``render``, then ``canvas.blit()``, which sends ipympl's difference
  image at once (no draw request from the page in between).

Each variant runs in a scratch notebook of its own (``build/bench-ipympl/``), one explorer
alone (no chapter around it), and the first slider is dragged as in `bench_drag`. The page
timestamps the slider's values and each new picture: the ``<img>``'s load for the image
widget, a ``drawImage`` onto the canvas for ipympl. For ipympl the kernel writes the frame's
number into a 6x6-pixel patch in the figure's corner (red + 256 green, blue 77), which the
page reads back from the canvas after each paint, and the frame's values are looked up in the
kernel afterwards. Frames per second, the median lag from the input to the picture that shows
it, and the kernel's CPU time per frame are printed for each (`lab_drag.analyse`).

ipympl is not among the book's requirements: run ``pip install ipympl`` in the venv first
(the figures in README.md were taken with ipympl 0.10.0). Without it this prints why and
stops. Prints; never asserts.

Usage: ``python benchmarks/bench_ipympl.py [EXPLORER ...]`` (class names; default: the
pole-zero, modes and wind-model explorers).
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_drag  # noqa: E402

from book import lab_drag  # noqa: E402
from book.browser import launch  # noqa: E402

DEFAULT = ("PoleZeroExplorer", "ModesExplorer", "WindModelExplorer")
SCRATCH = ROOT / "build" / "bench-ipympl"
TAG_BLUE = 77

SETUP = """
import json, time
import ipywidgets as w
from IPython.display import display
from flightlib.explorers import all_explorers
explorer = next(c for c in all_explorers() if c.__name__ == {name!r})()
"""

IMAGE_CELL = """
box = explorer.widget()
box.add_class("bench-box")
display(box)
"""

IPYMPL_CELL = """
from matplotlib.patches import Rectangle
from ipympl.backend_nbagg import new_figure_manager_given_figure

fig = explorer.figure
manager = new_figure_manager_given_figure(1, fig)
canvas = fig.canvas
canvas.header_visible = canvas.footer_visible = canvas.resizable = False
canvas.toolbar_visible = False
# the frame's number, in pixels the page reads back: drawn over the blitted frame, never part
# of the explorer's background
tag = Rectangle((0, 0), 6, 6, transform=None, antialiased=False, animated=True, lw=0)
fig.add_artist(tag)
shown, cpu_s = [], []
sliders = {{c.name: c.widget() for c in explorer.controls}}


def frame(change=None):
    c0 = time.process_time()
    values = {{n: s.value for n, s in sliders.items()}}
    explorer.drafting = True
    try:
        explorer.update(**values)
        explorer.render()
    finally:
        explorer.drafting = False
    n = len(shown)
    shown.append(values)
    tag.set_color(((n % 256) / 255, (n // 256 % 256) / 255, {blue} / 255))
    fig.draw_artist(tag)
    canvas.blit()
    cpu_s.append(time.process_time() - c0)


for s in sliders.values():
    s.observe(frame, names="value")
# nothing is drawn before the page's canvas has asked for its first picture (ipympl sends
# the figure when its view reports 'initialized'; a picture sent before would go into the
# widget's state as a bare base64 string, which its view cannot load)
box = w.VBox([w.VBox(list(sliders.values())), canvas])
box.add_class("bench-box")
display(box)
"""

IPYMPL_RECORDS = """
import json as _json
print(_json.dumps({"shown": shown, "cpu_s": cpu_s}))
"""

CANVAS_PROBE_JS = """
(box) => {
  const track = box.querySelector('.noUi-target');
  const probe = {inputs: [], frames: [], down: null, up: null};
  track.noUiSlider.on('slide.probe', (values, handle, unencoded) => {
    probe.inputs.push([performance.now(), unencoded[handle]]);
  });
  const canvases = [...box.querySelectorAll('canvas')];
  const shown = canvases.reduce((a, b) => (a.width * a.height >= b.width * b.height ? a : b));
  const draw = CanvasRenderingContext2D.prototype.drawImage;
  CanvasRenderingContext2D.prototype.drawImage = function (...args) {
    const out = draw.apply(this, args);
    if (this.canvas === shown) {
      const p = this.getImageData(2, shown.height - 3, 1, 1).data;
      if (p[2] === BLUE) probe.frames.push([performance.now(), p[0] + 256 * p[1]]);
    }
    return out;
  };
  window.addEventListener('mousedown', () => { probe.down = performance.now(); }, true);
  window.addEventListener('mouseup', () => { probe.up = performance.now(); }, true);
  window.__dragProbe = probe;
  return shown.width + 'x' + shown.height;
}
""".replace("BLUE", str(TAG_BLUE))


def _notebook(name: str, variant: str) -> Path:
    import nbformat

    cells = [nbformat.v4.new_code_cell(SETUP.format(name=name).strip())]
    if variant == "image":
        cells.append(nbformat.v4.new_code_cell(IMAGE_CELL.strip()))
    else:
        cells.append(nbformat.v4.new_code_cell(IPYMPL_CELL.format(blue=TAG_BLUE).strip()))
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    SCRATCH.mkdir(parents=True, exist_ok=True)
    path = SCRATCH / f"{name}-{variant}.ipynb"
    nbformat.write(nb, path)
    return path


def _caption(explorer_cls, values: dict) -> str:
    """A caption in `LiveFigure.caption`'s layout ("label = value; ..."), for `analyse`."""
    return "; ".join(f"{c.label} = {values.get(c.name, c.value)!r}"
                     for c in explorer_cls.controls)


def run_session(names, log=print) -> list[dict]:
    from playwright.sync_api import sync_playwright

    records = []
    with lab_drag.jupyter_lab() as (base, token, runtime), sync_playwright() as p:
        browser = launch(p)
        page = browser.new_page(viewport={"width": 1280, "height": 1000})
        errors: list[str] = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        for name in names:
            cls = lab_drag.explorer_class(name)
            control = next(c for c in cls.controls if c.kind != "choice")
            index = cls.controls.index(control)
            for variant in ("image", "ipympl"):
                rel = _notebook(name, variant).relative_to(ROOT).as_posix()
                page.goto(f"{base}/lab/tree/{rel}?reset&token={token}", wait_until="load")
                page.locator(".jp-Notebook .jp-Cell").first.wait_for(timeout=120_000)
                lab_drag.run_all(page)
                page.wait_for_function("""() => {
                    const p = [...document.querySelectorAll('""" + lab_drag.CODE_PROMPTS + """')]
                      .map(e => e.textContent);
                    const box = document.querySelector('.bench-box');
                    return p.length > 0 && p.every(t => /\\[\\d+\\]/.test(t)) && box
                      && (box.querySelector('img.widget-image') || box.querySelector('canvas'));
                    }""", timeout=300_000, polling=500)
                box = page.locator(".bench-box").first
                box.evaluate("(el) => el.scrollIntoView({block: 'start'})")
                page.wait_for_timeout(1500)     # ipympl: the page's 'initialized' round trip
                box.evaluate(lab_drag.PROBE_JS if variant == "image" else CANVAS_PROBE_JS)
                lab_drag.drag_slider(page, box)
                page.wait_for_timeout(int(1e3 * lab_drag.SETTLE_WAIT_S))
                probe = page.evaluate("window.__dragProbe")
                if variant == "image":
                    kernel = lab_drag.kernel_cpu(base, token, runtime)
                else:
                    got = lab_drag.kernel_json(base, token, runtime, IPYMPL_RECORDS)
                    shown = got.get("shown", [])
                    probe["frames"] = [(t, _caption(cls, shown[n])) for t, n in probe["frames"]
                                       if n < len(shown)]
                    kernel = {"draft_cpu_s": got.get("cpu_s", [])}
                record = lab_drag.analyse(probe, control.kind, index, kernel)
                record.update(explorer=name, variant=variant, control=control.name,
                              page_errors=list(errors))
                errors.clear()
                records.append(record)
                log(f"{name} [{variant}]: {record['distinct']} frames, {record['fps']:.1f}/s, "
                    f"lag {record['lag_ms']:.0f} ms, kernel CPU {record['cpu_ms']:.1f} ms/frame")
                lab_drag.shutdown_kernels(base, token)
        browser.close()
    return records


def table(records: list[dict]) -> str:
    lines = [f"{'explorer':20s} {'variant':8s} {'inputs':>6s} {'frames':>6s} {'fps':>5s} "
             f"{'lag ms':>6s} {'CPU ms':>6s} {'settle ms':>9s}  errors"]
    for r in records:
        settle = "never" if r["settle_ms"] is None else f"{r['settle_ms']:.0f}"
        lines.append(f"{r['explorer']:20s} {r['variant']:8s} {r['inputs']:6d} "
                     f"{r['distinct']:6d} {r['fps']:5.1f} {r['lag_ms']:6.0f} "
                     f"{r['cpu_ms']:6.1f} {settle:>9s}  {len(r['page_errors'])}")
    by = {}
    for r in records:
        by.setdefault(r["explorer"], {})[r["variant"]] = r
    ratios = [v["image"]["fps"] / v["ipympl"]["fps"] for v in by.values()
              if {"image", "ipympl"} <= set(v) and v["ipympl"]["fps"] > 0]
    if ratios:
        lines.append(f"frames per second, image widget / ipympl: median "
                     f"{statistics.median(ratios):.2f} over {len(ratios)} explorers")
    return "\n".join(lines)


def main(argv=None) -> None:
    try:
        import ipympl
    except ImportError:
        print("bench_ipympl: ipympl is not installed (it is not among the book's requirements);"
              " `.venv/bin/pip install ipympl` to compare the live figure's transports")
        return
    names = list(argv) if argv else list(DEFAULT)
    print(f"The live figure's transport in a real JupyterLab: image widget against ipympl "
          f"{ipympl.__version__} (targets: >= 8 distinct frames/s, median lag < 100 ms)")
    records = bench_drag.timed_session(run_session, table, names)
    (SCRATCH / "records.json").write_text(json.dumps(records, default=str))


if __name__ == "__main__":
    main(sys.argv[1:])
