"""The explorer base class: a figure drawn from control values, blitted, swept for the book."""

from __future__ import annotations

import itertools
import re
import time
from contextlib import contextmanager
from html import escape

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .._validation import as_flag, as_int
from ..plotting import text_chunks
from ._accessibility import accessible_animation, figure_description
from ._controls import Control
from ._glyphs import GlyphCache

#: The fewest frames a static sweep may have: enough to follow a parameter's effect step by
#: step (the default grid has this many).
MIN_FRAMES = 12


def _listed(names: list[str]) -> str:
    """``["a", "b", "c"]`` as ``"a, b and c"``."""
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]

__all__ = ["Explorer", "MODEL_ERRORS", "nice_limit"]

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
    values put back on exit (``rc_context`` copies, validates and restores every rcParam,
    some three hundred, at every redraw)."""
    import matplotlib

    rc = matplotlib.rcParams
    old = {k: rc[k] for k in params}
    rc.update(params)
    try:
        yield
    finally:
        rc.update(old)


class Explorer:
    """Base class of the chapter explorers (see the package docstring).

    Subclasses set ``controls`` (a tuple of `Control`) and ``figsize``, and implement
    ``setup(fig)``, ``compute(**values)`` and ``draw(result)``.
    """

    controls: tuple[Control, ...] = ()
    #: ``(WIDTH, height)`` [in]. The book shows a sweep in its 688 CSS px column, shrunk from
    #: the figure's ``WIDTH * dpi`` px, so the smallest text of `RC`, 11 pt, is
    #: 11 * 100 / 72 * 688 / 940 = 11.2 CSS px there, above the book's 11 px floor
    #: (`flightlib.plotting.MIN_TEXT_PX`); in JupyterLab the live image is 940 px wide.
    figsize: tuple[float, float] = (9.4, 4.6)
    WIDTH = 9.4
    #: 100 dots per inch: one image pixel per screen pixel in JupyterLab.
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
            # Lay the figure out once, then freeze it: the axes of an explorer do not move
            # between updates, so a layout at every redraw would be work for nothing.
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
        their text from cached glyph bitmaps (`GlyphCache`: the same pixels, without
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
        `GlyphCache` meanwhile (unless ``glyph_cache`` is False)."""
        from contextlib import nullcontext

        if not self.glyph_cache:
            return nullcontext()
        glyphs = self.__dict__.setdefault("_glyphs", GlyphCache())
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
        only a faint colour fringe at 1:1 (the dashed coloured curves stay distinct), and the
        encoding and the image are smaller than at full colour resolution. The frame shown at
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
        from ._live import LiveFigure

        live = LiveFigure(self, sliders)
        box = w.VBox([w.VBox(list(sliders.values())), live.image])
        box.live = live           # the tests and benchmarks read its stats
        return box

    def sweep(self, name: str, values=None, *, interval_ms: int = 250, alt: str | None = None,
              **fixed):
        """A kernel-free stand-in for the widget: the figure at each of ``values`` of control
        ``name`` (default: `MIN_FRAMES` points of its range; fewer is an error, as is a choice
        swept through fewer than all its options), other controls at ``fixed`` or default.
        Below the player a sentence names the controls the live `widget` has besides.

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
        frames = list(control.grid(MIN_FRAMES) if values is None else values)
        # a choice is swept through all its options; a number through MIN_FRAMES or more
        least = len(control.options) if control.kind == "choice" else MIN_FRAMES
        if len(frames) < least:
            raise ValueError(f"values must hold at least {least} settings (a sweep shows a "
                             f"parameter's effect frame by frame), got {len(frames)}")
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
        # the size of the smallest text of a frame, in every frame's PNG text chunks (the book's
        # figure test reads it): measured on a full draw at the first setting
        self.update(**{**fixed, name: frames[0]})
        title.set_text(f"{control.label} = {shown(frames[0])}")
        metadata = text_chunks(self.figure)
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
                        writer.grab_frame(facecolor=facecolor, transparent=False,
                                          metadata=metadata)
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
        description = alt.strip() if alt is not None else figure_description(self.figure)
        settings = [f"{control.label} = {shown(v)}" for v in frames]
        others = [c.label for c in self.controls if c.name != name]
        page = accessible_animation(html, description, control.label, settings)
        if others:
            page += ('<p class="flightlib-sweep-live">This page sweeps ' + escape(control.label)
                     + ' only. The live explorer, run in JupyterLab, also lets you change '
                     + escape(_listed(others)) + '.</p>')
        return HTML(page)
