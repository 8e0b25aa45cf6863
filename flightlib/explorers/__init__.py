"""Interactive explorers: the ipywidgets apps of the chapters, on one shared mechanism.

An explorer is a figure plus a set of controls. A subclass declares its ``controls``,
builds its axes and artists once in ``setup``, computes a result from the control values
in ``compute`` (pure: it calls flightlib and returns data) and moves the artists in
``draw``. The base class gives every explorer the same behaviour:

* ``update(**values)`` computes and redraws; if the values are outside what the model
  accepts (flightlib raises ``ValueError``/``TypeError``, or the numbers overflow) the
  figure shows the message instead of a traceback, and ``update`` returns it.
* ``widget()`` is the live app for JupyterLab (sliders driving ``update``).
* ``sweep(name, values)`` is the static stand-in for the HTML book: the same figure
  drawn at each value of one control and packed as a JavaScript animation with a
  scrubbing slider (matplotlib's ``to_jshtml``), so the page responds without a kernel.
* ``corners()`` lists control settings at the extremes and on a grid, for the tests
  that drive every explorer across its range.

The chapter explorers live in submodules named after their chapter's library module
(``flightlib.explorers.transforms``, ...); this package holds what they share.

A frame of a drag should cost the kernel a few milliseconds of CPU: on a two-core machine the
browser needs the other core meanwhile. Two things were seen to cost far more than their
arithmetic. A numpy matrix product (``@``, ``dot``) goes to OpenBLAS, which for a
matrix-vector product of a few thousand elements wakes its second thread; that thread then
spins for tens of milliseconds after the call, and waits for a core when the machine is busy
(10 ms for a 361 x 19 product, against 0.05 ms on one thread). The fix is the kernel's
environment, ``OPENBLAS_NUM_THREADS=1``, which the Makefile exports and ``binder/postBuild``
writes into the ``python3`` kernel spec; a kernel started without it (the library installed
on its own) stays fast where ``compute`` writes its per-frame sums as ``np.einsum``, as the
propeller explorer does. And a text whose string changes at every frame is laid out glyph by
glyph by matplotlib (some 40 us a glyph): keep what does not change in static texts, which
the blitted background holds, and animate only the numbers.
"""

from __future__ import annotations

import itertools
import re
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .._validation import as_flag, as_int

__all__ = ["Control", "Explorer", "MODEL_ERRORS", "nice_limit", "all_explorers"]

#: Exceptions that mean "these control values are outside the model", shown as a message.
#: Anything else escaping ``compute`` is a bug and propagates.
MODEL_ERRORS = (ValueError, TypeError, ArithmeticError, np.linalg.LinAlgError)


def nice_limit(value: float, floor: float = 1e-12) -> float:
    """The smallest of 1, 2, 5 times a power of ten that is >= |value| (and >= ``floor``).

    Explorers set axis limits from it, so that the limits, and hence the cached background of
    a blitted redraw, change only when the data cross one of these steps.

    Examples
    --------
    >>> nice_limit(0.37), nice_limit(-1.2), nice_limit(0.0, 1e-3)
    (0.5, 2.0, 0.001)
    """
    from .._validation import as_scalar

    value = as_scalar(value, "value")
    floor = as_scalar(floor, "floor", positive=True)
    v = max(abs(value), floor)
    exponent = np.floor(np.log10(v))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10**exponent >= v * (1 - 1e-12):
            return float(m * 10**exponent)
    return float(10 ** (exponent + 1))


@contextmanager
def _rc_set(params: dict):
    """``matplotlib.rc_context(params)`` for these keys alone: they are set, and their old
    values put back on exit. ``rc_context`` copies and restores every rcParam (some three
    hundred, validated), which took a sixth of a blitted redraw."""
    import matplotlib

    rc = matplotlib.rcParams
    old = {k: rc[k] for k in params}
    rc.update(params)
    try:
        yield
    finally:
        rc.update(old)


@dataclass(frozen=True)
class Control:
    """One control of an explorer.

    Parameters
    ----------
    name : str
        Keyword passed to ``Explorer.compute``.
    label : str
        What the slider shows, with units, e.g. ``"ζ [-]"``.
    value : float or str
        Starting value.
    low, high : float, optional
        Range of a numeric control (for ``kind="log"``, the values themselves, not exponents).
    step : float, optional
        Slider step (numeric kinds).
    kind : {"float", "int", "log", "choice"}
        Slider type; ``"choice"`` takes ``options``.
    options : tuple
        The choices of a ``"choice"`` control.
    """

    name: str
    label: str
    value: float | int | str
    low: float | None = None
    high: float | None = None
    step: float | None = None
    kind: str = "float"
    options: tuple = field(default_factory=tuple)

    def __post_init__(self):
        from .._validation import as_choice, as_scalar

        for field_name in ("name", "label"):
            text = getattr(self, field_name)
            if not isinstance(text, str) or not text:
                raise TypeError(f"{field_name} must be a non-empty string, got {text!r:.40}")
        as_choice(self.kind, "kind", ("float", "int", "log", "choice"))
        if self.kind == "choice":
            if self.value not in self.options:
                raise ValueError(f"value {self.value!r} of control {self.name!r} is not one of "
                                 f"its options {self.options}")
            return
        low = as_scalar(self.low, "low")
        high = as_scalar(self.high, "high")
        value = as_scalar(self.value, "value")
        if not low < high:
            raise ValueError(f"control {self.name!r} needs low < high, got {low}, {high}")
        if not low <= value <= high:
            raise ValueError(f"value of control {self.name!r} must lie in [low, high] = "
                             f"[{low}, {high}], got {value}")
        if self.step is not None:
            as_scalar(self.step, "step", positive=True)
        if self.kind == "log" and low <= 0:
            raise ValueError(f"log control {self.name!r} needs low > 0, got {low}")

    def grid(self, n: int = 5) -> list:
        """``n`` values spanning the control's range, ends included (all options for a choice)."""
        if self.kind == "choice":
            return list(self.options)
        if self.kind == "log":
            return list(np.geomspace(self.low, self.high, n))
        if self.kind == "int":
            return sorted({int(round(v)) for v in np.linspace(self.low, self.high, n)})
        return list(np.linspace(self.low, self.high, n))

    def widget(self):
        """The ipywidgets control for this spec."""
        import ipywidgets as w

        style = {"description_width": "initial"}
        layout = w.Layout(width="95%")
        if self.kind == "choice":
            return w.Dropdown(options=list(self.options), value=self.value,
                              description=self.label, style=style)
        if self.kind == "int":
            return w.IntSlider(value=int(self.value), min=int(self.low), max=int(self.high),
                               step=int(self.step or 1), description=self.label,
                               continuous_update=True, style=style, layout=layout)
        if self.kind == "log":
            lo, hi = np.log10(self.low), np.log10(self.high)
            return w.FloatLogSlider(value=float(self.value), base=10, min=lo, max=hi,
                                    step=self.step or (hi - lo) / 100, description=self.label,
                                    continuous_update=True, style=style, layout=layout)
        return w.FloatSlider(value=float(self.value), min=self.low, max=self.high,
                             step=self.step or (self.high - self.low) / 100,
                             description=self.label, continuous_update=True,
                             readout_format=".3g", style=style, layout=layout)


class Explorer:
    """Base class of the chapter explorers (see the package docstring).

    Subclasses set ``controls`` (a tuple of `Control`) and ``figsize``, and implement
    ``setup(fig)``, ``compute(**values)`` and ``draw(result)``.
    """

    controls: tuple[Control, ...] = ()
    figsize: tuple[float, float] = (9.0, 5.0)
    #: 100 dots per inch: a figure 11 inches wide fills a notebook 1280 px wide at one image
    #: pixel per screen pixel, and the 12-point text of `RC` is 17 px high, readable on a
    #: classroom projector from the back of the room.
    dpi: int = 100
    #: Text sizes of every explorer figure [pt].
    RC = {"font.size": 12.0, "axes.titlesize": 12.0, "axes.labelsize": 12.0,
          "xtick.labelsize": 11.0, "ytick.labelsize": 11.0, "legend.fontsize": 11.0,
          "figure.titlesize": 13.0}
    #: True while a live figure draws a draft during a drag; ``compute`` may then use a
    #: coarser grid (set only by `LiveFigure`; the static sweep and the tests see False).
    drafting: bool = False

    def __init__(self):
        import matplotlib

        with matplotlib.rc_context(self.RC):
            self.figure = Figure(figsize=self.figsize, dpi=self.dpi, layout="constrained")
            FigureCanvasAgg(self.figure)
            self.setup(self.figure)
            for ax in self.figure.axes:  # ticks made later (at a draw) keep these sizes
                ax.tick_params(which="both", labelsize=self.RC["xtick.labelsize"])
        # a (blank) figure title, so that the layout reserves the room `sweep` writes in
            self._sweep_title = self.figure.suptitle(self.figure.get_suptitle() or " ",
                                                     fontsize=self.RC["figure.titlesize"])
            self._message = self.figure.text(
                0.5, 0.5, "", ha="center", va="center", wrap=True, fontsize=13, zorder=100,
                bbox={"boxstyle": "round", "fc": "lightyellow", "ec": "0.5"}, visible=False)
            self.message: str | None = None
            self.update()
            # Lay the figure out once, then freeze it: constrained layout costs two thirds of
            # a redraw, and the axes of an explorer do not move between updates.
            self.figure.canvas.draw()
            self.figure.set_layout_engine("none")

    # -- to be provided by subclasses -------------------------------------------------
    def setup(self, fig: Figure) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def compute(self, **values):  # pragma: no cover - abstract
        raise NotImplementedError

    def draw(self, result) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def strip_text(self, rows: int, fontsize: float = 11.0):
        """A text along the bottom of the figure, below every axes (call it in ``setup``).

        The constrained layout is told to leave ``rows`` lines of ``fontsize`` free at the
        bottom, so readouts written there never cover a curve. Returns the (empty) Text.
        """
        rows = as_int(rows, "rows", low=1)
        height = (rows * 1.3 * fontsize / 72 + 0.12) / self.figure.get_figheight()
        from matplotlib.layout_engine import ConstrainedLayoutEngine

        engine = self.figure.get_layout_engine()
        if isinstance(engine, ConstrainedLayoutEngine):  # else the subclass places its axes
            engine.set(rect=(0.0, height, 1.0, 1.0 - height))
        text = self.figure.text(0.01, 0.06 / self.figure.get_figheight(), "", ha="left",
                                va="bottom", fontsize=fontsize, family="monospace")
        text.set_in_layout(False)
        return text

    # -- shared behaviour -------------------------------------------------------------
    @property
    def defaults(self) -> dict:
        """The starting value of every control."""
        return {c.name: c.value for c in self.controls}

    def update(self, **values) -> str | None:
        """Compute and redraw at ``values`` (missing ones take their defaults).

        Returns ``None`` on success, or the message shown in the figure when the values are
        outside the model.
        """
        unknown = set(values) - {c.name for c in self.controls}
        if unknown:
            raise TypeError(f"unknown control(s) {sorted(unknown)}; this explorer has "
                            f"{[c.name for c in self.controls]}")
        merged = {**self.defaults, **values}
        self.values = merged
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise", under="ignore"):
                result = self.compute(**merged)
            with _rc_set(self.RC):  # a legend made in draw gets the RC sizes
                self.draw(result)
        except MODEL_ERRORS as exc:
            self.message = f"No result at these settings:\n{exc}"
            self._message.set_text(self.message)
            self._message.set_visible(True)
            return self.message
        self.message = None
        self._message.set_visible(False)
        return None

    def animated_artists(self) -> list:
        """Artists that change at every update (lines, markers, texts, a legend).

        Subclasses that list them get blitted redraws: while the rest of the figure (axis
        limits, labels, titles) is unchanged, ``render`` restores a cached background and draws
        only these. The default, an empty list, redraws everything every time.
        """
        return []

    def _static_key(self, dynamic) -> tuple:
        """Everything outside ``dynamic`` whose change requires a full redraw."""
        dyn = {id(a) for a in dynamic}
        key = [self.message, self.figure.get_size_inches().tobytes()]
        for ax in self.figure.axes:
            key += [ax.get_xlim(), ax.get_ylim(), ax.get_xscale(), ax.get_yscale(),
                    ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax.get_visible()]
            legend = ax.get_legend()
            if legend is not None and id(legend) not in dyn:
                key.append(tuple(t.get_text() for t in legend.get_texts()))
            key += [(t.get_text(), t.get_visible()) for t in ax.texts if id(t) not in dyn]
        key += [(t.get_text(), t.get_visible()) for t in self.figure.texts if id(t) not in dyn]
        return tuple(key)

    #: How many backgrounds `render` keeps (one per setting of the static parts: an explorer
    #: whose axis limits step between a few levels finds each level's background again).
    background_cache = 6
    #: Whether `render` draws the animated texts from cached glyphs (False: matplotlib's own
    #: text drawing; the test compares the two).
    glyph_cache = True

    def render(self) -> None:
        """Draw the figure on its Agg canvas (what a redraw costs; used by the benchmarks).

        Blitted when the subclass lists its `animated_artists` and nothing else changed: the
        background (everything else) is drawn once per setting of the static parts and kept
        (the last `background_cache` of them), and the animated artists are drawn over it,
        their text from cached glyph bitmaps (`_GlyphCache`: the same pixels, without
        FreeType's layout and rasterization at every frame).
        """
        canvas = self.figure.canvas
        dynamic = [a for a in self.animated_artists() if a is not None]
        if not dynamic:
            canvas.draw()
            return
        key = self._static_key(dynamic)
        backgrounds = self.__dict__.setdefault("_backgrounds", {})
        if key not in backgrounds:
            shown = [a.get_visible() for a in dynamic]
            for a in dynamic:
                a.set_visible(False)
            self._full_draw()
            backgrounds[key] = canvas.copy_from_bbox(self.figure.bbox)
            while len(backgrounds) > self.background_cache:
                backgrounds.pop(next(iter(backgrounds)))     # the oldest
            for a, v in zip(dynamic, shown, strict=True):
                a.set_visible(v)
        else:
            backgrounds[key] = backgrounds.pop(key)          # now the newest
            canvas.restore_region(backgrounds[key])
        with self._text_from_cache():
            self._draw_animated(dynamic)

    def _text_from_cache(self):
        """Context manager: the canvas's renderer draws plain text through the explorer's
        `_GlyphCache` meanwhile (unless ``glyph_cache`` is False)."""
        from contextlib import nullcontext

        if not self.glyph_cache:
            return nullcontext()
        glyphs = self.__dict__.setdefault("_glyphs", _GlyphCache())
        return glyphs.installed(self.figure.canvas.get_renderer())

    def _full_draw(self) -> None:
        """``canvas.draw()``, its plain text from the glyph cache (the same pixels)."""
        with self._text_from_cache():
            self.figure.canvas.draw()

    def _draw_animated(self, dynamic) -> None:
        for a in dynamic:
            if a.get_visible():
                (a.axes or self.figure).draw_artist(a)

    def png(self, full: bool = False) -> bytes:
        """The figure as PNG bytes (what the live widget shows at rest), after a `render`, or
        after a full ``canvas.draw()`` if ``full`` (the pixels of a static `sweep` frame)."""
        return self._encode("png", full)

    def jpeg(self) -> bytes:
        """The figure as JPEG bytes after a `render`: the live widget's draft during a drag.

        Quality 85 with the colour at half resolution (4:2:0): a figure of thin lines loses
        only a faint colour fringe at 1:1 (looked at: the dashed coloured curves stay
        distinct), and against quality 90 at full colour resolution the encoding takes half
        the time and the image a quarter fewer bytes to send and decode. The frame shown at
        rest is a PNG.
        """
        return self._encode("jpeg", False)

    def _encode(self, fmt: str, full) -> bytes:
        import io

        from PIL import Image

        if as_flag(full, "full"):
            self._full_draw()
        else:
            self.render()
        buf = io.BytesIO()
        # the canvas's RGBA buffer read in place as RGBX (no copy; the JPEG encoder takes
        # RGBX as it is, which halves a draft's encoding time), alpha dropped
        canvas = self.figure.canvas
        image = Image.frombuffer("RGBX", canvas.get_width_height(), canvas.buffer_rgba(),
                                 "raw", "RGBX", 0, 1)
        if fmt == "png":
            image.convert("RGB").save(buf, format="png", compress_level=1)
        else:
            image.save(buf, format="jpeg", quality=85, subsampling=2)
        return buf.getvalue()

    def timed_update(self, **values) -> float:
        """Seconds taken by ``update(**values)`` plus a full redraw."""
        t0 = time.perf_counter()
        self.update(**values)
        self.render()
        return time.perf_counter() - t0

    def corners(self, n: int = 3) -> list[dict]:
        """Control settings at every combination of ``n`` grid values per control.

        With ``n=2`` these are the corners of the control box; the default ``n=3`` adds the
        midpoints. Choice controls contribute all their options.
        """
        names = [c.name for c in self.controls]
        grids = [c.grid(n) for c in self.controls]
        return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*grids)]

    def widget(self):
        """The live app: the controls above the figure, which follows the sliders as they move.

        The sliders send their value continuously while dragged. The figure is one
        ``ipywidgets.Image`` whose PNG is replaced in place (the output area never grows or
        flickers), driven by `LiveFigure`: a change is drawn at once, and the page, which keeps
        one update in flight, sends its newest value when the frame is out, so a redraw always
        draws the newest values and stale ones are dropped. While the sliders move the redraw
        is a draft (blitted, and cheaper where the explorer's ``compute``/``draw`` look at
        ``drafting``); once they rest for `LiveFigure.settle_s` the same values are drawn again
        in full, which is the figure the static `sweep` shows.
        """
        import ipywidgets as w

        sliders = {c.name: c.widget() for c in self.controls}
        live = LiveFigure(self, sliders)
        box = w.VBox([w.VBox(list(sliders.values())), live.image])
        box.live = live           # the tests and benchmarks read its counters
        return box

    def sweep(self, name: str, values=None, *, interval_ms: int = 250, alt: str | None = None,
              **fixed):
        """A kernel-free stand-in for the widget: the figure at each of ``values`` of control
        ``name`` (default: 12 points of its range), other controls at ``fixed`` or default.

        The frame image carries a text alternative: ``alt`` (what the figure shows; by default
        one made from the panels' titles and axis labels) followed by the control's current
        value, updated as the frame changes. The slider is labelled with the control's label
        and announces its value (``aria-valuetext``) to a screen reader.

        Returns
        -------
        IPython.display.HTML
            A matplotlib JavaScript animation whose slider scrubs through the values.
        """
        import tempfile
        from pathlib import Path

        import matplotlib
        from IPython.display import HTML
        from matplotlib.animation import HTMLWriter
        from matplotlib.colors import to_rgba

        control = {c.name: c for c in self.controls}.get(name)
        if control is None:
            raise ValueError(f"name must be one of {[c.name for c in self.controls]}, "
                             f"got {name!r}")
        if alt is not None and (not isinstance(alt, str) or not alt.strip()):
            raise TypeError(f"alt must be a non-empty string, got {alt!r:.40}")
        frames = list(control.grid(12) if values is None else values)
        if not frames:
            raise ValueError("values must hold at least one setting")
        title = self._sweep_title
        blank = title.get_text()

        def shown(value):
            return f"{value:.3g}" if isinstance(value, (float, np.floating)) else str(value)

        # The frames are written by matplotlib's HTMLWriter, the writer of
        # ``FuncAnimation.to_jshtml``, with the same settings (frame rate from the interval,
        # frames saved at the figure's dpi on the facecolor composited to white), so the page
        # is the same; but each frame is drawn once. ``Animation.save`` would also redraw the
        # canvas after every frame (``draw_idle``) before saving it, and update to the first
        # value once more first; and ``savefig`` lays out a figure that has a layout engine
        # with a dry draw, though an explorer's layout is frozen after ``__init__``: so the
        # engine (a placeholder) is set aside while the frames are saved. Plain text is drawn
        # from the glyph cache, as in `render` (the same pixels, tested).
        r, g, b, a = to_rgba(self.figure.get_facecolor())
        facecolor = a * np.array([r, g, b]) + 1 - a
        engine = self.figure.get_layout_engine()
        writer = HTMLWriter(fps=1000 / interval_ms, embed_frames=True, default_mode="once",
                            embed_limit=40.0)
        try:
            with matplotlib.rc_context({"figure.autolayout": False,
                                        "figure.constrained_layout.use": False}):
                self.figure.set_layout_engine(None)
            with tempfile.TemporaryDirectory(prefix="flightlib-sweep-") as tmp:
                path = Path(tmp) / "sweep.html"
                with writer.saving(self.figure, path, self.figure.dpi), \
                        self._text_from_cache():
                    for value in frames:
                        self.update(**{**fixed, name: value})
                        title.set_text(f"{control.label} = {shown(value)}")
                        writer.grab_frame(facecolor=facecolor, transparent=False)
                html = path.read_text()
        finally:
            self.figure.set_layout_engine(engine)
            title.set_text(blank)
        self.update(**fixed)
        # The template links Font Awesome 4 from a CDN for its button icons; a book read
        # offline cannot fetch it, and the book theme and JupyterLab ship Font Awesome.
        html = html.replace('<link rel="stylesheet"\nhref="https://maxcdn.bootstrapcdn.com/'
                            'font-awesome/4.4.0/css/font-awesome.min.css">', "")
        html = re.sub(r'<link[^>]*font-awesome[^>]*>', "", html)
        description = alt.strip() if alt is not None else _figure_description(self.figure)
        settings = [f"{control.label} = {shown(v)}" for v in frames]
        return HTML(_accessible_animation(html, description, control.label, settings))


_IDENTITY_16_16 = np.array([[0x10000, 0], [0, 0x10000]])   # FreeType's 16.16 unit matrix


class _GlyphCache:
    """Agg text drawing with the glyph layouts and bitmaps kept between frames.

    Matplotlib's Agg renderer lays a string out with FreeType and renders every glyph at
    every draw; for the readouts of an explorer, redrawn at every frame of a drag, that is
    most of a blitted redraw. This draws the same glyphs the same way
    (``RendererAgg._draw_text_glyphs_and_boxes``): each glyph is rendered at its position in
    1/64 pixel, and a glyph moved by whole pixels has the same bitmap moved by as many
    pixels, so the bitmap is kept per glyph, size and sub-pixel offset, and the layout per
    string and font. A string's glyphs are then pasted into as few images as keep the pixels
    (`_compose`) and those are kept per string and sub-pixel placement, so that a string
    drawn again costs one or two calls of the renderer instead of one per glyph. Mathtext,
    rotated, non-antialiased text or text with font features or a language falls back to the
    renderer's own ``draw_text``.
    """

    #: glyph bitmaps or layouts kept before the caches are emptied (a bitmap is a few hundred
    #: bytes)
    limit = 20000
    #: strings' images kept before the caches are emptied (a line across the figure is some
    #: 20 kB; a drag over a slider's hundred steps makes a hundred or two)
    string_limit = 2000

    @staticmethod
    def _supported() -> bool:
        """Whether this matplotlib has the private Agg and FT2Font methods the cache copies
        (checked for the pinned release); without them every text goes to ``draw_text``."""
        try:
            from matplotlib.backends.backend_agg import RendererAgg, get_hinting_flag  # noqa: F401
            from matplotlib.ft2font import FT2Font, RenderMode  # noqa: F401
        except ImportError:
            return False
        return (all(hasattr(FT2Font, name) for name in ("_layout", "_set_transform",
                                                       "_render_glyph"))
                and hasattr(RendererAgg, "_prepare_font"))

    def __init__(self):
        self.layouts: dict = {}
        self.bitmaps: dict = {}
        self.strings: dict = {}
        self.supported = self._supported()

    def installed(self, renderer):
        """Context manager: ``renderer.draw_text`` goes through this cache meanwhile."""
        from contextlib import contextmanager

        @contextmanager
        def patch():
            renderer.draw_text = lambda *args, **kwargs: self.draw_text(renderer, *args,
                                                                        **kwargs)
            try:
                yield
            finally:
                del renderer.draw_text

        return patch()

    def draw_text(self, renderer, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        from matplotlib.backends.backend_agg import RendererAgg

        plain = (not ismath and angle == 0 and gc.get_antialiased()
                 and (mtext is None or (not mtext.get_fontfeatures()
                                        and not mtext.get_language())))
        if not (plain and self.supported):
            return RendererAgg.draw_text(renderer, gc, x, y, s, prop, angle, ismath, mtext)
        from matplotlib.backends.backend_agg import get_hinting_flag

        if (max(len(self.bitmaps), len(self.layouts)) > self.limit
                or len(self.strings) > self.string_limit):
            self.layouts.clear()
            self.bitmaps.clear()
            self.strings.clear()
        size = prop.get_size_in_points()
        flags = get_hinting_flag()
        lkey = (s, hash(prop), size, renderer.dpi, flags)
        layout = self.layouts.get(lkey)
        if layout is None:
            font = renderer._prepare_font(prop)
            items = font._layout(s, flags=flags)
            layout = ([(item.ft_object, item.glyph_index) for item in items],
                      np.array([item.x for item in items], float),
                      np.array([item.y for item in items], float))
            self.layouts[lkey] = layout
        glyphs, dx, dy = layout
        if not glyphs:
            return None
        height = renderer.height
        # the pen positions in 26.6 fixed point, as _draw_text_glyphs_and_boxes sets them
        # (round(0x40 * (x + dx)): the same double arithmetic, rounded half to even)
        px = np.rint(0x40 * (x + dx)).astype(np.int64)
        py = np.rint(0x40 * (height - y + dy)).astype(np.int64)
        ox, oy = int(px[0]) >> 6, int(py[0]) >> 6      # the string's whole-pixel origin
        px -= ox << 6
        py -= oy << 6
        skey = (lkey, px.tobytes(), py.tobytes())
        runs = self.strings.get(skey)
        if runs is None:
            runs = self._compose(glyphs, px.tolist(), py.tolist(), size, renderer.dpi, flags)
            self.strings[skey] = runs
        draw = renderer._renderer.draw_text_image
        for image, row, col in runs:
            # draw_text_image's y is downwards & the bitmap bottom side
            draw(image, col + ox, int(height) - oy + row + image.shape[0], 0, gc)
        return None

    def _bitmap(self, font, glyph, size, dpi, flags, fx, fy):
        """A glyph's bitmap rendered at the sub-pixel pen offset (fx, fy) [1/64 px]:
        (buffer, left, top), kept."""
        from matplotlib.ft2font import RenderMode

        bkey = (id(font), glyph, size, dpi, flags, fx, fy)
        hit = self.bitmaps.get(bkey)
        if hit is None:
            font.set_size(size, dpi)
            font._set_transform(_IDENTITY_16_16, [fx, fy])
            bitmap = font._render_glyph(glyph, flags, RenderMode.NORMAL)
            hit = (bitmap.buffer.copy(), bitmap.left, bitmap.top, font)
            self.bitmaps[bkey] = hit    # font kept alive with it, so its id stays unique
        return hit

    def _compose(self, glyphs, px, py, size, dpi, flags) -> list:
        """A string's glyph bitmaps pasted into as few images as keep the pixels: a run of
        glyphs none of whose inked pixels overlap is one image (a pixel then gets one blend
        with the coverage it would get from its one glyph, and blending a zero coverage
        leaves a pixel as it is), and a glyph that inks a pixel of the run starts the next
        run, so that overlapping glyphs are blended one after the other, in the string's
        order, as matplotlib draws them. Returns [(image, top row, left column)], relative to
        the string's whole-pixel origin (canvas rows downwards)."""
        placed = []
        for (font, glyph), x, y in zip(glyphs, px, py, strict=True):
            buffer, left, top, _ = self._bitmap(font, glyph, size, dpi, flags, x & 0x3F,
                                                y & 0x3F)
            if buffer.size:
                placed.append((buffer, -(top + (y >> 6)), left + (x >> 6)))
        if not placed:
            return []
        row0 = min(r for _, r, _ in placed)
        col0 = min(c for _, _, c in placed)
        rows = max(r + b.shape[0] for b, r, _ in placed) - row0
        cols = max(c + b.shape[1] for b, _, c in placed) - col0
        runs, canvas, box = [], None, None
        for buffer, r, c in placed:
            h, w = buffer.shape
            r, c = r - row0, c - col0
            if canvas is not None and np.minimum(canvas[r:r + h, c:c + w], buffer).any():
                runs.append((canvas, box))
                canvas = None
            if canvas is None:
                canvas, box = np.zeros((rows, cols), np.uint8), [r, c, r + h, c + w]
            np.maximum(canvas[r:r + h, c:c + w], buffer, out=canvas[r:r + h, c:c + w])
            box = [min(box[0], r), min(box[1], c), max(box[2], r + h), max(box[3], c + w)]
        runs.append((canvas, box))
        return [(np.ascontiguousarray(image[r0:r1, c0:c1]), r0 + row0, c0 + col0)
                for image, (r0, c0, r1, c1) in runs]


def _plain(text: str) -> str:
    """Mathtext in a matplotlib label as plain text for a screen reader ("$\\omega$" -> "ω")."""
    greek = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "zeta": "ζ",
             "eta": "η", "theta": "θ", "lambda": "λ", "mu": "μ", "nu": "ν", "xi": "ξ", "pi": "π",
             "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ", "chi": "χ", "psi": "ψ",
             "omega": "ω", "Delta": "Δ", "Lambda": "Λ", "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
             "Sigma": "Σ", "cdots": "...", "bullet": "•", "infty": "∞", "log": "log"}
    text = re.sub(r"\\([A-Za-z]+)", lambda m: greek.get(m.group(1), m.group(1)), text)
    text = text.replace("$", "").replace("{", "").replace("}", "")
    return " ".join(text.split())


def _figure_description(figure) -> str:
    """A text alternative made from the panels of ``figure``: title, y against x label."""
    panels = []
    for ax in figure.axes:
        if not ax.get_visible():
            continue
        what = " against ".join(_plain(t) for t in (ax.get_ylabel(), ax.get_xlabel()) if t)
        heading = _plain(ax.get_title())
        text = f"{heading}: {what}" if heading and what else heading or what
        if text:
            panels.append(text)
    if not panels:
        return "Explorer figure"
    count = "one panel" if len(panels) == 1 else f"{len(panels)} panels"
    return f"Explorer figure, {count}: " + "; ".join(panels)


def _accessible_animation(html: str, description: str, label: str, settings: list[str]) -> str:
    """Give matplotlib's ``to_jshtml`` animation a text alternative and a labelled slider.

    The frame image gets ``alt`` = ``description`` plus the setting it shows, kept current by
    a small script as the frame changes; the range input gets ``aria-label`` = ``label`` and an
    ``aria-valuetext`` naming the setting.
    """
    import html as html_lib
    import json

    found = re.search(r'<img id="(_anim_img[0-9a-f]+)"', html)
    slider = re.search(r'<input id="(_anim_slider[0-9a-f]+)"', html)
    if found is None or slider is None:  # pragma: no cover - a changed matplotlib template
        raise RuntimeError("matplotlib's animation template has no frame image or slider")
    alts = [f"{description} (shown at {s}; frame {k + 1} of {len(settings)})"
            for k, s in enumerate(settings)]
    esc = html_lib.escape
    html = html.replace(found.group(0), f'{found.group(0)} alt="{esc(alts[0])}"', 1)
    html = html.replace(slider.group(0), f'{slider.group(0)} aria-label="{esc(label)}" '
                        f'aria-valuetext="{esc(settings[0])}"', 1)
    script = (
        "<script>(function() {\n"
        f"  var img = document.getElementById({json.dumps(found.group(1))});\n"
        f"  var slider = document.getElementById({json.dumps(slider.group(1))});\n"
        f"  var alts = {json.dumps(alts)};\n  var settings = {json.dumps(settings)};\n"
        "  function sync() {\n    var k = parseInt(slider.value) || 0;\n"
        "    if (k >= 0 && k < alts.length) {\n      img.alt = alts[k];\n"
        "      slider.setAttribute('aria-valuetext', settings[k]);\n    }\n  }\n"
        "  if (img && slider) {\n"
        "    new MutationObserver(sync).observe(img, {attributes: true, "
        "attributeFilter: ['src']});\n"
        "    slider.addEventListener('input', sync);\n  }\n"
        "})();</script>\n")
    return html + script


def _running_loop():
    """The event loop running this code (the kernel's, inside a comm handler), or None."""
    import asyncio

    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


def _shown(value) -> str:
    """A control value as the live figure's caption writes it (12 significant digits)."""
    if isinstance(value, (float, np.floating)):
        return format(float(value), ".12g")
    return str(value)


class LiveFigure:
    """The figure of a live explorer, redrawn as its sliders move, never behind them.

    The page keeps the kernel fed with the newest value only: ipywidgets' ``WidgetModel``
    keeps at most one update of a slider in flight, and sends the next one (the newest value,
    older ones merged away) only when the kernel reports idle after handling it. The kernel
    reports idle only when the comm handler returns, so a change is drawn at once, inside the
    handler: while a frame is drawn the newest value waits in the page, where newer values
    replace it, rather than in the kernel's queue, where it would go stale. The next frame
    therefore always shows the newest value the page had when the kernel became free, with no
    fixed delay and no queue of old frames.

    Changes that arrive in one turn of the kernel's event loop (several sliders set by code in
    a cell, or messages that queued while a frame was drawn) are coalesced: the first is
    drawn at once, the rest only record the newest values and schedule one redraw on the
    event loop (``call_soon``), which draws the newest; stale ones are never drawn.

    A redraw while the sliders move is a draft: ``explorer.drafting`` is True (an explorer
    may then compute on a coarser grid or leave out a readout), the figure is blitted
    (`Explorer.render`) and sent as a JPEG (`Explorer.jpeg`: a third of a PNG's encoding
    time). When no change has come for `settle_s` seconds, the same values are drawn again in
    full, with a full ``canvas.draw()``: the pixels of the static `Explorer.sweep` frame at
    those values. Outside an event loop (a plain script, the tests) every change is drawn in
    full at once.

    Parameters
    ----------
    explorer : Explorer
        The explorer to draw.
    sliders : dict
        Control name -> ipywidgets control; their ``value`` traits are observed.

    Attributes
    ----------
    image : ipywidgets.Image
        The figure, as a ``data:`` URL (``format="url"``, the value ``data:image/jpeg;base64,``
        or ``data:image/png;base64,`` and the encoded bytes; `picture` decodes it): the page
        decodes such an image in place, where the default, a Blob URL, goes through the
        browser's blob registry first (measured in JupyterLab on two cores: the Blob URL's
        image loaded some 10 ms later). Besides ``flightlib-live-figure``, its ``<img>``
        carries the class ``flightlib-shows:`` + the URL-quoted `shown`, set in the same
        message as the pixels, so that a page can tell which values an image shows. An
        image widget rather than ipympl's canvas, by measurement: dragged in JupyterLab
        with the same update and blitted render, ipympl's frames (a PNG of the changed
        pixels) came at 7.9-10.5 per second with a median lag of 109-147 ms, this widget's
        at 10.7-13.5 per second and 56-72 ms, in all six explorers
        (``benchmarks/bench_ipympl.py``).
    shown : str
        The control values of the current image, ``caption(values)``.
    frames : int
        Frames sent so far (JPEG drafts and PNG full frames).
    changes : int
        Slider changes received so far.
    cpu_s : list of float
        CPU seconds of each frame (compute, draw and encoding).
    draft_cpu_s : list of float
        The same for the drafts alone (the frames drawn while the sliders move).
    draft_wall_s : list of float
        Wall-clock seconds of each draft, from the change to the frame handed to the comm.
    wait_s : list of float
        Wall-clock seconds from each draft handed to the comm to the next change, while the
        sliders move (the round trip through the page: the kernel is free meanwhile).
    draft_split_s : list of tuple
        CPU seconds of each draft in its three parts: ``update`` (compute and draw), the
        image (the blitted render and its JPEG) and the message (the widget's state sent
        to the page).
    """

    #: Seconds without a change after which a draft is redrawn in full (the rest delay).
    settle_s = 0.25

    def __init__(self, explorer: Explorer, sliders: dict):
        import ipywidgets as w

        if not isinstance(explorer, Explorer):
            raise TypeError(f"explorer must be an Explorer, got {type(explorer).__name__}")
        self.explorer = explorer
        self.sliders = dict(sliders)
        unknown = set(self.sliders) - {c.name for c in explorer.controls}
        if unknown:
            raise ValueError(f"sliders name unknown controls {sorted(unknown)}")
        self.frames = 0
        self.changes = 0
        self.cpu_s: list[float] = []
        self.draft_cpu_s: list[float] = []
        self.draft_wall_s: list[float] = []
        self.wait_s: list[float] = []
        self.draft_split_s: list[tuple[float, float, float]] = []
        self._sent_at = None          # perf_counter when the last draft was handed over
        self._scheduled = False      # a redraw is scheduled on the event loop
        self._drew_this_turn = False  # a draft was drawn in this turn of the event loop
        self._settle_timer = None
        self._draft_shown = False
        self.latest = self._values()
        width, height = explorer.figure.canvas.get_width_height()
        self.image = w.Image(format="url", width=width, height=height,
                             layout=w.Layout(max_width="100%", height="auto"))
        self._send(draft=False)
        for slider in self.sliders.values():
            slider.observe(self._changed, names="value")

    def _values(self) -> dict:
        return {name: slider.value for name, slider in self.sliders.items()}

    @property
    def picture(self) -> tuple[str, bytes]:
        """The current image: its format (``"jpeg"`` for a draft, ``"png"`` at rest) and its
        encoded bytes, decoded from `image`'s data URL."""
        import base64

        head, _, data = bytes(self.image.value).partition(b";base64,")
        return head.removeprefix(b"data:image/").decode(), base64.b64decode(data)

    def caption(self, values: dict) -> str:
        """What the image at ``values`` shows: ``"label = value; ..."`` for every control, in
        the order of ``explorer.controls``, floats to 12 significant digits."""
        merged = {**self.explorer.defaults, **values}
        return "; ".join(f"{c.label} = {_shown(merged[c.name])}" for c in self.explorer.controls)

    def _changed(self, change) -> None:
        if self._sent_at is not None and self._draft_shown:
            self.wait_s.append(time.perf_counter() - self._sent_at)
            self._sent_at = None
        self.latest = self._values()
        self.changes += 1
        if self._scheduled:
            return                   # the pending redraw will draw these values
        loop = _running_loop()
        if loop is None:
            self._send(draft=False)
            return
        if self._drew_this_turn:     # a burst: one more redraw, of the newest values
            self._scheduled = True
            loop.call_soon(self._redraw, loop)
            return
        self._redraw(loop)           # at once: the kernel stays busy until the frame is out

    def _new_turn(self) -> None:
        self._drew_this_turn = False

    def _redraw(self, loop) -> None:
        self._scheduled = False
        self._send(draft=True)
        self._drew_this_turn = True
        loop.call_soon(self._new_turn)
        if self._settle_timer is not None:
            self._settle_timer.cancel()
        self._settle_timer = loop.call_later(self.settle_s, self._settle)

    def _settle(self) -> None:
        self._settle_timer = None
        if not self._scheduled and self._draft_shown:
            self._send(draft=False)

    def _send(self, draft: bool) -> None:
        c0, w0 = time.process_time(), time.perf_counter()
        values = dict(self.latest)
        explorer = self.explorer
        explorer.drafting = draft
        try:
            explorer.update(**values)
            c1 = time.process_time()
            image = explorer.jpeg() if draft else explorer.png(full=True)
            c2 = time.process_time()
        finally:
            explorer.drafting = False
        import base64
        from urllib.parse import quote

        self.shown = self.caption(values)
        url = b"data:image/%s;base64,%s" % (b"jpeg" if draft else b"png",
                                            base64.b64encode(image))
        with self.image.hold_sync():  # one message: the pixels and what they show
            self.image.value = url
            self.image._dom_classes = ("flightlib-live-figure",
                                       "flightlib-shows:" + quote(self.shown, safe=""))
        self._draft_shown = draft
        self.frames += 1
        self.cpu_s.append(time.process_time() - c0)
        if draft:
            self.draft_cpu_s.append(self.cpu_s[-1])
            self.draft_split_s.append((c1 - c0, c2 - c1, self.cpu_s[-1] - (c2 - c0)))
            self._sent_at = time.perf_counter()
            self.draft_wall_s.append(self._sent_at - w0)


def all_explorers() -> list[type[Explorer]]:
    """Every explorer class defined in this package's chapter submodules, in module order."""
    import importlib
    import inspect
    import pkgutil

    found = []
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, Explorer) and cls is not Explorer and \
                    cls.__module__ == module.__name__:
                found.append(cls)
    return found
