"""The glyph cache: Agg text drawn from cached glyph bitmaps, the same pixels as matplotlib's.

This is the one module of the explorers that uses private matplotlib API (``RendererAgg.
_prepare_font``, ``FT2Font._layout``, ``_set_transform``, ``_render_glyph`` and the Agg
renderer's ``draw_text_image``), and only through :class:`GlyphCache`, which is enabled for
the matplotlib releases its pixel test has passed on (`TESTED_MATPLOTLIB`) and falls back to
matplotlib's own text drawing at the first error. ``benchmarks/run.py`` times the explorers'
redraws with and without it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["GlyphCache", "TESTED_MATPLOTLIB"]

#: Minor releases of matplotlib on which ``tests/test_explorers.py`` found the cache's pixels
#: equal to matplotlib's own; on any other the cache stays off.
TESTED_MATPLOTLIB = ("3.11",)

_IDENTITY_16_16 = np.array([[0x10000, 0], [0, 0x10000]])   # FreeType's 16.16 unit matrix


# The private matplotlib calls, each in one place (the fallback test replaces them).
def _prepare_font(renderer, prop):
    return renderer._prepare_font(prop)


def _layout(font, s, flags):
    return font._layout(s, flags=flags)


def _render_glyph(font, glyph, flags, fx, fy):
    from matplotlib.ft2font import RenderMode

    font._set_transform(_IDENTITY_16_16, [fx, fy])
    return font._render_glyph(glyph, flags, RenderMode.NORMAL)


def _paste(renderer, image, x, y, gc):
    renderer._renderer.draw_text_image(image, x, y, 0, gc)


class GlyphCache:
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
        """Whether the cache may draw: this matplotlib's minor release is one the pixel test
        (``tests/test_explorers.py``) has passed on (`TESTED_MATPLOTLIB`), and it has the
        private Agg and FT2Font methods the cache copies. Otherwise every text goes to
        matplotlib's own ``draw_text``."""
        import matplotlib

        if ".".join(matplotlib.__version__.split(".")[:2]) not in TESTED_MATPLOTLIB:
            return False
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
        #: The error that switched the cache off (None while it draws).
        self.failure: BaseException | None = None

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
        """``RendererAgg.draw_text``, from cached glyphs where the text is plain. At the first
        error of any kind in the private methods it copies (a changed signature, a missing
        attribute), the cache switches itself off for good (`failure` holds the error) and
        that text, and every later one, is drawn by matplotlib."""
        from matplotlib.backends.backend_agg import RendererAgg

        plain = (not ismath and angle == 0 and gc.get_antialiased()
                 and (mtext is None or (not mtext.get_fontfeatures()
                                        and not mtext.get_language())))
        if plain and self.supported:
            try:
                return self._draw_cached(renderer, gc, x, y, s, prop)
            except Exception as exc:  # noqa: BLE001 - any error of private API: fall back
                self.supported = False
                self.failure = exc
                self.layouts.clear()
                self.bitmaps.clear()
                self.strings.clear()
        return RendererAgg.draw_text(renderer, gc, x, y, s, prop, angle, ismath, mtext)

    def _draw_cached(self, renderer, gc, x, y, s, prop):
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
            font = _prepare_font(renderer, prop)
            items = _layout(font, s, flags)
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
        for image, row, col in runs:
            # draw_text_image's y is downwards & the bitmap bottom side
            _paste(renderer, image, col + ox, int(height) - oy + row + image.shape[0], gc)
        return None

    def _bitmap(self, font, glyph, size, dpi, flags, fx, fy):
        """A glyph's bitmap rendered at the sub-pixel pen offset (fx, fy) [1/64 px]:
        (buffer, left, top), kept."""
        bkey = (id(font), glyph, size, dpi, flags, fx, fy)
        hit = self.bitmaps.get(bkey)
        if hit is None:
            font.set_size(size, dpi)
            bitmap = _render_glyph(font, glyph, flags, fx, fy)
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
