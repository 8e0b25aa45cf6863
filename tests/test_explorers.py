"""Every explorer, driven across the corners and a grid of its controls, shows a result or a
clear message, never a traceback; its static sweep renders. No browser is needed."""

import numpy as np
import pytest

from flightlib.explorers import Control, all_explorers
from flightlib.explorers._base import MIN_FRAMES

CLASSES = all_explorers()


def test_each_chapter_module_has_an_explorer():
    assert CLASSES, "no explorer found in flightlib.explorers"


@pytest.fixture(scope="module", params=CLASSES, ids=lambda c: c.__name__)
def explorer(request):
    return request.param()


def test_defaults_give_a_result(explorer):
    assert explorer.update() is None, explorer.message


def test_corners_never_raise(explorer):
    # corners(3): every combination of low, middle and high values of every control. Every
    # setting is computed and drawn; one in seven is also rendered to pixels (a full Agg
    # render costs ~0.1 s, and rendering problems show up in draw() already).
    messages = []
    for k, values in enumerate(explorer.corners(3)):
        outcome = explorer.update(**values)
        assert outcome is None or (isinstance(outcome, str) and outcome.strip())
        if outcome is not None:
            messages.append(outcome)
        if k % 7 == 0:
            explorer.render()
    # a message must be a sentence, not a bare exception repr
    for message in messages:
        assert "Traceback" not in message


def test_random_settings_never_raise(explorer):
    rng = np.random.default_rng(20261213)
    for _ in range(15):
        values = {}
        for c in explorer.controls:
            if c.kind == "choice":
                values[c.name] = c.options[rng.integers(len(c.options))]
            elif c.kind == "int":
                values[c.name] = int(rng.integers(int(c.low), int(c.high) + 1))
            elif c.kind == "log":
                values[c.name] = float(np.exp(rng.uniform(np.log(c.low), np.log(c.high))))
            else:
                values[c.name] = float(rng.uniform(c.low, c.high))
        outcome = explorer.update(**values)
        assert outcome is None or isinstance(outcome, str)


def test_unknown_control_is_refused(explorer):
    with pytest.raises(TypeError, match="unknown control"):
        explorer.update(no_such_control=1.0)


def test_widget_builds(explorer):
    import ipywidgets

    assert isinstance(explorer.widget(), ipywidgets.Widget)


def test_sweep_is_an_html_animation(explorer):
    first = next(c for c in explorer.controls if c.kind != "choice")
    html = explorer.sweep(first.name, first.grid(MIN_FRAMES)).data
    assert "<input" in html and "anim" in html.lower()
    assert explorer.update() is None


def test_control_spec_validation():
    with pytest.raises(ValueError, match="low < high"):
        Control("a", "a", 1.0, 2.0, 1.0)
    with pytest.raises(ValueError, match="not one of"):
        Control("k", "k", "z", kind="choice", options=("x", "y"))
    with pytest.raises(ValueError, match="kind must be"):
        Control("a", "a", 1.0, 0.0, 2.0, kind="slider")
    with pytest.raises(ValueError, match="log control"):
        Control("a", "a", 1.0, 0.0, 2.0, kind="log")


# -- the live figure ---------------------------------------------------------------------
def _first_slider(explorer):
    return next(c for c in explorer.controls if c.kind != "choice")


def _values_along(control, n):
    if control.kind == "log":
        return [float(v) for v in np.geomspace(control.low, control.high, n)]
    if control.kind == "int":
        return sorted({int(v) for v in np.linspace(control.low, control.high, n).round()})
    return [float(v) for v in np.linspace(control.low, control.high, n)]


def test_live_figure_draws_each_change_at_once_outside_an_event_loop(explorer):
    box = explorer.widget()
    live = box.live
    control = _first_slider(explorer)
    slider = live.sliders[control.name]
    value = _values_along(control, 3)[-1]
    frames = live.stats.frames
    slider.value = value
    assert live.stats.frames == frames + 1
    assert f"{control.label} = " in live.shown
    assert live.image.format == "url"
    assert bytes(live.image.value).startswith(b"data:image/png;base64,")
    kind, data = live.picture
    assert kind == "png" and data[:8] == b"\x89PNG\r\n\x1a\n"
    assert any(k.startswith("flightlib-shows:") for k in live.image._dom_classes)


def test_live_figure_draws_at_once_and_coalesces_a_burst(explorer):
    """In the kernel (an event loop), a change is drawn at once as a draft (the kernel stays
    busy, and the page holds its newer values, until the frame is out); more changes in the
    same turn of the loop give one more draft, of the newest values; once they rest, one full
    frame of the same values, `settle_s` after the last change: no stale frame."""
    import asyncio

    box = explorer.widget()
    live = box.live
    control = _first_slider(explorer)
    slider = live.sliders[control.name]
    burst = _values_along(control, 6)[1:]

    async def drag():
        loop = asyncio.get_running_loop()
        frames = live.stats.frames
        slider.value = burst[0]
        first = (live.stats.frames - frames, live.picture[0], live.shown)
        for value in burst[1:]:
            slider.value = value
        coalesced = live.stats.frames - frames
        await asyncio.sleep(0)          # the one scheduled redraw runs
        await asyncio.sleep(0.01)
        draft, shown_draft, draft_format = live.stats.frames, live.shown, live.picture[0]
        # the rest frame is due settle_s after the last change, not the first
        due = live._settle_timer.when() - loop.time()
        await asyncio.sleep(live.settle_s + 0.2)
        return frames, first, coalesced, draft, shown_draft, draft_format, due

    frames, first, coalesced, draft, shown_draft, draft_format, due = asyncio.run(drag())
    assert first == (1, "jpeg", live.caption({control.name: burst[0]})), \
        "the first change was not drawn at once as a draft of its value"
    assert coalesced == 1, f"{coalesced} frames drawn synchronously for a burst of {len(burst)}"
    assert draft == frames + 2, f"{draft - frames} drafts for a burst of {len(burst)} changes"
    assert 0.0 < due <= live.settle_s
    assert live.stats.frames == draft + 1, "no full frame once the slider rested"
    assert (draft_format, live.picture[0]) == ("jpeg", "png")
    assert live.picture[1][:3] == b"\x89PN"
    expected = live.caption({control.name: slider.value})
    assert shown_draft == live.shown == expected


def test_live_figure_draws_each_change_of_a_drag_at_once(explorer):
    """Changes that come in separate turns of the event loop (one comm message each, as the
    page sends them) are each drawn before the handler returns, with no delay."""
    import asyncio

    live = explorer.widget().live
    control = _first_slider(explorer)
    slider = live.sliders[control.name]
    values = _values_along(control, 4)[1:]

    async def drag():
        shown = []
        for value in values:
            slider.value = value
            shown.append(live.shown)
            await asyncio.sleep(0.001)  # the next message comes in a later turn
        return shown

    shown = asyncio.run(drag())
    assert shown == [live.caption({control.name: v}) for v in values]


def _pixels(png: bytes) -> np.ndarray:
    import io

    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def test_live_figure_at_rest_is_the_static_sweep_frame(explorer):
    """The live image at rest and the static sweep's frame at the same setting are the same
    figure: identical pixels everywhere outside the band of the sweep's title (the sweep
    writes the swept value there; the live figure leaves it blank, its sliders show it)."""
    import base64
    import re

    control = _first_slider(explorer)
    value = _values_along(control, 3)[1]
    html = explorer.sweep(control.name, [value] * MIN_FRAMES).data
    match = re.search(r'data:image/png;base64,([^"]+)"', html)
    assert match, "no PNG frame in the sweep"
    sweep = _pixels(base64.b64decode(re.sub(r"[\\\s]", "", match.group(1))))
    box = explorer.widget()
    box.live.sliders[control.name].value = value
    kind, data = box.live.picture
    assert kind == "png"
    live = _pixels(data)
    assert sweep.shape == live.shape
    height = live.shape[0]
    title = explorer._sweep_title
    explorer._sweep_title.set_text(f"{control.label} = {value}")   # room it takes when set
    bbox = title.get_window_extent(explorer.figure.canvas.get_renderer())
    title.set_text(" ")
    top, bottom = int(height - bbox.y1) - 2, int(height - bbox.y0) + 2
    mask = np.ones(height, bool)
    mask[max(top, 0):bottom] = False
    differ = np.any(sweep[mask] != live[mask], axis=-1)
    assert not differ.any(), (f"{int(differ.sum())} pixels differ outside the title band "
                              f"(rows {top}-{bottom} of {height} excluded)")


def test_blitted_text_from_cached_glyphs_has_the_same_pixels(explorer):
    """`Explorer.render` draws the animated texts from cached glyph bitmaps; along a drag of
    the first slider (the cache filling and then hit) every blitted frame has exactly the
    pixels of the same frame drawn with matplotlib's own text rendering."""
    control = _first_slider(explorer)
    for value in _values_along(control, 7) + _values_along(control, 4):
        explorer.update(**{control.name: value})
        explorer.render()
        cached = np.asarray(explorer.figure.canvas.buffer_rgba()).copy()
        explorer.glyph_cache = False
        try:
            explorer.render()
        finally:
            explorer.glyph_cache = True
        plain = np.asarray(explorer.figure.canvas.buffer_rgba())
        differ = np.any(cached != plain, axis=-1)
        assert not differ.any(), f"{int(differ.sum())} pixels differ at {value}"
    assert explorer._glyphs.bitmaps, "no glyph was drawn from the cache"


def test_glyph_cache_keeps_the_pixels_of_overlapping_glyphs():
    """The glyph cache pastes a string's glyphs into one image where no two of them ink the
    same pixel, and starts another image where they do; strings whose glyphs overlap (italic
    and bold pairs, slashes, tight kerning), in several fonts, colours and alphas, moved to
    other sub-pixel positions, keep exactly the pixels of matplotlib's own text drawing."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from flightlib.explorers._glyphs import GlyphCache

    fig = Figure(figsize=(6.0, 3.0), dpi=100)
    FigureCanvasAgg(fig)
    strings = ["ffi AVAWAY Tyj", "///\\\\\\ ΛΛΛ", "rf fj gjq", "ω = 0.0123 rad/km",
               "f_eff = 1.234, k_a = 0.567", "WAVE ζ σ Ψ", "xy" * 12]
    texts = []
    for k, s in enumerate(strings):
        texts.append(fig.text(0.02 + 0.03 * k, 0.9 - 0.12 * k, s, fontsize=(17, 12, 11)[k % 3],
                              family=("serif", "sans-serif", "monospace")[k % 3],
                              style="italic" if k % 2 else "normal",
                              weight="bold" if k % 3 == 1 else "normal",
                              color=("k", "C0", "C3")[k % 3], alpha=0.6 if k == 4 else None))
    cache = GlyphCache()
    assert cache.supported, "the glyph cache does not support this matplotlib"
    for step in range(4):
        for k, t in enumerate(texts):
            x, y = t.get_position()
            t.set_position((x + 0.0013 * (k + step), y + 0.0021 * step))  # new sub-pixels
        fig.canvas.draw()
        plain = np.asarray(fig.canvas.buffer_rgba()).copy()
        with cache.installed(fig.canvas.get_renderer()):
            fig.canvas.draw()
        cached = np.asarray(fig.canvas.buffer_rgba())
        differ = np.any(cached != plain, axis=-1)
        assert not differ.any(), f"{int(differ.sum())} pixels differ at step {step}"
    assert any(len(runs) > 1 for runs in cache.strings.values()), \
        "no string had overlapping glyphs: the test did not exercise the second image"


def _cached_and_plain(monkeypatch=None, name=None, replacement=None):
    """A figure's pixels drawn by matplotlib and through a glyph cache whose private call
    ``name`` (one of the module's wrappers of private matplotlib API) is replaced; and the
    cache."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from flightlib.explorers import _glyphs

    fig = Figure(figsize=(3.0, 1.0), dpi=100)
    FigureCanvasAgg(fig)
    fig.text(0.05, 0.4, "ω = 0.0123 rad/km", fontsize=12)
    fig.canvas.draw()
    plain = np.asarray(fig.canvas.buffer_rgba()).copy()
    cache = _glyphs.GlyphCache()
    if name is not None:
        monkeypatch.setattr(_glyphs, name, replacement)
    with cache.installed(fig.canvas.get_renderer()):
        fig.canvas.draw()
    return plain, np.asarray(fig.canvas.buffer_rgba()).copy(), cache


def _raises(*args, **kwargs):
    raise RuntimeError("private API changed")


# a changed signature as it would show: the real private method called with the arguments of
# another release (a positional flags, a keyword it does not know) raises TypeError
BROKEN = {
    "layout raises": ("_layout", _raises),
    "layout's signature changed": (
        "_layout", lambda font, s, flags: font._layout(s, flags=flags, hinting=flags)),
    "render's signature changed": (
        "_render_glyph", lambda font, glyph, flags, fx, fy: font._render_glyph(glyph, flags)),
    "paste's signature changed": (
        "_paste", lambda renderer, image, x, y, gc: renderer._renderer.draw_text_image(
            image, x, y, gc)),
}


@pytest.mark.parametrize("broken", list(BROKEN))
def test_glyph_cache_falls_back_when_private_api_breaks(broken, monkeypatch):
    """A private call that raises, or whose signature changed, switches the cache off at the
    first text; that text and the rest are drawn by matplotlib, with the same pixels."""
    plain, cached, cache = _cached_and_plain(monkeypatch, *BROKEN[broken])
    assert not cache.supported and cache.failure is not None, cache.failure
    assert (cached == plain).all()


def test_the_unbroken_glyph_cache_stays_on():
    plain, cached, cache = _cached_and_plain()
    assert cache.supported and cache.failure is None and cache.strings
    assert (cached == plain).all()


def test_glyph_cache_is_off_on_an_untested_matplotlib(monkeypatch):
    import matplotlib

    from flightlib.explorers._glyphs import TESTED_MATPLOTLIB, GlyphCache

    assert ".".join(matplotlib.__version__.split(".")[:2]) in TESTED_MATPLOTLIB
    monkeypatch.setattr(matplotlib, "__version__", "9.9.0")
    assert not GlyphCache().supported


def test_a_sweep_has_at_least_twelve_frames_and_names_the_live_controls(explorer):
    import base64
    import io
    import re

    from PIL import Image

    from flightlib.plotting import DPI_KEY, TEXT_KEY

    first = next(c for c in explorer.controls if c.kind != "choice")
    with pytest.raises(ValueError, match=f"at least {MIN_FRAMES} settings"):
        explorer.sweep(first.name, first.grid(MIN_FRAMES - 1))
    html = explorer.sweep(first.name).data
    frames = re.findall(r"data:image/png;base64,([^\"']+)", html)
    assert len(frames) == MIN_FRAMES
    info = Image.open(io.BytesIO(base64.b64decode(re.sub(r"[\\\s]", "", frames[0])))).info
    assert float(info[TEXT_KEY]) > 0 and float(info[DPI_KEY]) == explorer.dpi
    others = [c.label for c in explorer.controls if c.name != first.name]
    live = re.search(r'<p class="flightlib-sweep-live">(.*?)</p>', html)
    if others:
        assert live and all(label in live.group(1) for label in others)
    else:
        assert live is None
