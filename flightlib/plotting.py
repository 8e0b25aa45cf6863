"""Figure helpers shared by the chapters and the explorers.

Every helper draws on an ``ax`` it is given and returns the artists it made, so that a
caller (or an explorer) can update them. None changes global ``rcParams`` or calls
``pyplot``; a chapter decides how its figures are laid out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import is_color_like
from matplotlib.patches import FancyArrowPatch, Patch
from matplotlib.text import Text

from ._validation import as_array, as_choice, as_flag, as_int, as_scalar

__all__ = ["PALETTE", "LINESTYLES", "line_cycle", "label", "splane", "stem_lines",
           "mark_unstable_region", "DIAGRAM_FONTSIZE", "Block", "Arrow", "block", "arrow",
           "polyline_arrow", "COLUMN_WIDTH", "COLUMN_PX", "MIN_TEXT_PX", "BOOK_RC",
           "panels", "drawn_text_sizes", "text_px", "shown_text_px", "text_chunks",
           "book_png", "show_book_figures"]

#: Line colours that stay apart for readers with colour-vision deficiency: the blue,
#: vermillion, bluish green and reddish purple of Okabe & Ito's colour-universal-design
#: palette, indigo (Tol) and black. Each pair differs by CIEDE2000 >= 12 under the Machado et
#: al. (2009) protanopia, deuteranopia and tritanopia simulations and in normal vision, and
#: each has a contrast of at least 3:1 against the white page (WCAG 2.1, 1.4.11); Okabe-Ito's
#: orange, sky blue and yellow are left out for their 2.3:1 and lower contrast.
#: tests/test_colour_vision.py checks both.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#332288", "#000000")

#: Line styles paired with `PALETTE`, so that curves differ in more than colour (a figure
#: printed in grey or read by a reader who cannot tell the colours apart).
LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (8, 2)))


def _axes(ax) -> Axes:
    if not isinstance(ax, Axes):
        raise TypeError(f"ax must be a matplotlib Axes, got {type(ax).__name__}")
    return ax


def _text(value, name: str, *, optional: bool = False):
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, got {type(value).__name__} {value!r:.40}")
    return value


def _colour(value, name: str):
    if not is_color_like(value) or isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a matplotlib colour, got {value!r:.40}")
    return value


def line_cycle(n: int = len(PALETTE)):
    """The first ``n`` colours of `PALETTE`, each with its own line style from `LINESTYLES`.

    Give it to one axes with ``ax.set_prop_cycle(line_cycle())``, or to every later figure of
    a notebook with ``plt.rcParams["axes.prop_cycle"] = line_cycle()`` (then the colour names
    ``"C0"`` ... ``"C5"`` mean the `PALETTE` colours). Curves drawn without an explicit colour
    or style then differ in both. The library itself never changes ``rcParams``.

    Parameters
    ----------
    n : int
        Number of colour/style pairs, 1 to ``len(PALETTE)``.

    Returns
    -------
    cycler.Cycler
        ``color`` and ``linestyle`` cycled together.

    Examples
    --------
    >>> [style["color"] for style in line_cycle(2)]
    ['#0072B2', '#D55E00']
    """
    from cycler import cycler

    n = as_int(n, "n", low=1, high=len(PALETTE))
    return cycler(color=list(PALETTE[:n]), linestyle=list(LINESTYLES[:n]))


def label(ax, xlabel: str, ylabel: str, title: str | None = None, *, grid: bool = True):
    """Label both axes (units belong in the strings, e.g. ``"t [s]"``) and add a light grid.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> label(ax, "t [s]", "x [m]").get_xlabel()
    't [s]'
    """
    ax = _axes(ax)
    xlabel, ylabel = _text(xlabel, "xlabel"), _text(ylabel, "ylabel")
    title = _text(title, "title", optional=True)
    grid = as_flag(grid, "grid")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    if grid:
        ax.grid(True, alpha=0.3)
    return ax


def splane(ax, poles=(), zeros=(), *, pole_label="poles", zero_label="zeros", color="C0",
           axes_lines: bool = True):
    """Plot poles (x) and zeros (o) in the complex s-plane.

    Parameters
    ----------
    ax : matplotlib Axes
    poles, zeros : array_like of complex
        Roots to mark [1/s].

    Returns
    -------
    (pole_artist, zero_artist) : tuple of Line2D
        Update them with ``set_data(real, imag)``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> pa, za = splane(Figure().subplots(), [-1 + 2j, -1 - 2j], [-3.0])
    >>> pa.get_xdata().tolist()
    [-1.0, -1.0]
    """
    ax = _axes(ax)
    p = np.atleast_1d(as_array(poles, "poles", ndim=(0, 1), min_size=0, complex_ok=True))
    z = np.atleast_1d(as_array(zeros, "zeros", ndim=(0, 1), min_size=0, complex_ok=True))
    pole_label, zero_label = _text(pole_label, "pole_label"), _text(zero_label, "zero_label")
    color = _colour(color, "color")
    axes_lines = as_flag(axes_lines, "axes_lines")
    if axes_lines:
        ax.axhline(0.0, color="0.6", lw=0.8, zorder=0)
        ax.axvline(0.0, color="0.6", lw=0.8, zorder=0)
    (pa,) = ax.plot(p.real, p.imag, "x", ms=9, mew=2, color=color, label=pole_label,
                    linestyle="none")
    (za,) = ax.plot(z.real, z.imag, "o", ms=8, mfc="none", mew=1.5, color=color,
                    label=zero_label, linestyle="none")
    label(ax, r"Re $s$ [1/s]", r"Im $s$ [rad/s]")
    return pa, za


def stem_lines(ax, x, y, *, color="C0", baseline=0.0, **kw):
    """Vertical lines from ``baseline`` to ``y`` at each ``x`` (a line spectrum); returns them.

    Unlike ``Axes.stem`` the result is one ``LineCollection`` plus markers, which is cheap to
    update in an explorer: ``segments.set_segments(...)`` and ``markers.set_data(...)``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> lines, markers = stem_lines(Figure().subplots(), [1.0, 2.0], [0.5, 0.25])
    >>> len(lines.get_segments())
    2
    """
    ax = _axes(ax)
    x = as_array(x, "x", ndim=1, min_size=0)
    y = as_array(y, "y", ndim=1, min_size=0)
    if x.shape != y.shape:
        raise ValueError(f"x and y must have the same length, got {x.size} and {y.size}")
    color = _colour(color, "color")
    baseline = as_scalar(baseline, "baseline")
    segs = [((xi, baseline), (xi, yi)) for xi, yi in zip(x, y, strict=True)]
    lines = ax.vlines(x, baseline, y, color=color, **kw) if len(x) else ax.vlines([], 0, 0)
    lines.set_segments(segs)
    (markers,) = ax.plot(x, y, "o", ms=4, color=color, linestyle="none")
    return lines, markers


def mark_unstable_region(ax, *, alpha: float = 0.07):
    """Shade the right half of the s-plane (Re s > 0), where roots mean instability.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> mark_unstable_region(Figure().subplots()).get_alpha()
    0.07
    """
    ax = _axes(ax)
    alpha = as_scalar(alpha, "alpha", nonnegative=True, high=1.0)
    from matplotlib.patches import Rectangle
    from matplotlib.transforms import blended_transform_factory

    # x in data units from 0 to far right, y spanning the axes; added as a plain artist so
    # that it does not enter the autoscaling limits.
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    rect = Rectangle((0.0, 0.0), 1e12, 1.0, transform=trans, color="C3", alpha=alpha, lw=0,
                     zorder=0)
    ax.add_artist(rect)
    return rect


# --------------------------------------------------------------------------------------
# Block diagrams
# --------------------------------------------------------------------------------------
#: Font size [pt] of the block-diagram helpers' text, chosen for a projector: a figure 10-12 in
#: wide shown about 800 px wide on the page sets 12 pt text at 11-13 px (the 9-10 pt the
#: chapters' diagrams used before came out 8-10 px).
DIAGRAM_FONTSIZE = 12.0


def _point(value, name: str) -> np.ndarray:
    p = as_array(value, name, ndim=1)
    if p.size != 2:
        raise ValueError(f"{name} must be a point (x, y), got {p.size} numbers")
    return p


@dataclass(frozen=True)
class Block:
    """A drawn block: its patch, its text and the mid-points of its four sides [data units].

    ``left``, ``right``, ``top`` and ``bottom`` are where arrows into and out of the block
    start and end (on the outline of a box, on the circle of a summing junction).
    """

    patch: Patch
    label: Text
    center: tuple
    width: float
    height: float

    @property
    def left(self) -> tuple:
        return (self.center[0] - self.width / 2, self.center[1])

    @property
    def right(self) -> tuple:
        return (self.center[0] + self.width / 2, self.center[1])

    @property
    def top(self) -> tuple:
        return (self.center[0], self.center[1] + self.height / 2)

    @property
    def bottom(self) -> tuple:
        return (self.center[0], self.center[1] - self.height / 2)


@dataclass(frozen=True)
class Arrow:
    """A drawn arrow: its patch and its label's text (None without one)."""

    patch: FancyArrowPatch
    label: Text | None


def block(ax, xy, text: str, *, width: float = 2.0, height: float = 0.8, shape: str = "round",
          facecolor="white", fontsize: float = DIAGRAM_FONTSIZE, linewidth: float = 1.3) -> Block:
    """Draw a block of a block diagram centred at ``xy`` with ``text`` inside.

    Parameters
    ----------
    ax : matplotlib Axes
        Usually with ``ax.axis("off")``; the block is given in its data units.
    xy : (float, float)
        Centre [data units].
    text : str
        The block's text (may hold several lines and mathtext).
    width, height : float
        Outer size [data units], the rounding included; for ``shape="circle"`` the diameter
        is ``width`` and ``height`` is ignored.
    shape : {"round", "square", "circle"}
        A box with rounded corners, a plain box, or a circle (a summing junction; round on
        axes with equal aspect, ``ax.set_aspect("equal")``).
    facecolor : colour
        Fill; the block hides lines drawn beneath it.
    fontsize : float
        [pt]; default `DIAGRAM_FONTSIZE`.
    linewidth : float
        Outline width [pt].

    Returns
    -------
    Block
        Its ``left``, ``right``, ``top`` and ``bottom`` points are the ends for `arrow`.

    See Also
    --------
    arrow : a signal between blocks.
    polyline_arrow : a signal with corners (feedback paths).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> b = block(ax, (3.0, 1.0), "$G(s)$", width=2.0, height=1.0)
    >>> b.left, b.top
    ((2.0, 1.0), (3.0, 1.5))
    """
    from matplotlib.patches import Circle, FancyBboxPatch

    ax = _axes(ax)
    x, y = _point(xy, "xy")
    text = _text(text, "text")
    width = as_scalar(width, "width", positive=True)
    height = as_scalar(height, "height", positive=True)
    shape = as_choice(shape, "shape", ("round", "square", "circle"))
    facecolor = _colour(facecolor, "facecolor")
    fontsize = as_scalar(fontsize, "fontsize", positive=True)
    linewidth = as_scalar(linewidth, "linewidth", nonnegative=True)
    style = dict(fc=facecolor, ec="black", lw=linewidth, zorder=3)
    if shape == "circle":
        height = width
        patch = Circle((x, y), width / 2, **style)
    else:
        # the rounding pad grows the box on every side: draw the inner box smaller by it
        pad = 0.06 * min(width, height) if shape == "round" else 0.0
        patch = FancyBboxPatch((x - width / 2 + pad, y - height / 2 + pad), width - 2 * pad,
                               height - 2 * pad, boxstyle=f"{shape},pad={pad}", **style)
    ax.add_patch(patch)
    inside = ax.text(x, y, text, ha="center", va="center", fontsize=fontsize, zorder=4)
    return Block(patch, inside, (float(x), float(y)), width, height)


def _label(ax, anchor, text, offset, ha, va, fontsize, color):
    return ax.annotate(text, xy=anchor, xytext=offset, textcoords="offset points", ha=ha,
                       va=va, fontsize=fontsize, color=color, zorder=4)


def arrow(ax, start, end, text: str | None = None, *, text_at: str = "middle",
          offset=(0.0, 4.0), ha: str | None = None, va: str | None = None, color="black",
          linestyle: str = "-", linewidth: float = 1.4, head: bool = True,
          curvature: float = 0.0, fontsize: float = DIAGRAM_FONTSIZE) -> Arrow:
    """Draw a signal arrow from ``start`` to ``end`` (data units), with an optional label.

    The arrow runs exactly between the two points (no shrinking), so it meets a `Block`'s
    side when given ``block.left`` or ``block.right``; the head's tip is at ``end``.

    Parameters
    ----------
    ax : matplotlib Axes
    start, end : (float, float)
        Tail and tip [data units].
    text : str, optional
        The signal's name.
    text_at : {"middle", "end", "start"}
        Where the label is anchored.
    offset : (float, float)
        The label's offset from its anchor [pt]: a gap in points keeps the same look on any
        axes. Default 4 pt above.
    ha, va : str, optional
        The label's alignment; by default centred above the middle, or left of the anchor
        and vertically centred at the ends.
    color : colour
        Of the arrow and its label.
    linestyle : str
        Of the shaft, e.g. "--".
    linewidth : float
        [pt].
    head : bool
        False draws a plain line.
    curvature : float
        0 for straight; otherwise matplotlib's ``arc3`` ``rad``: the arc's control point lies
        ``curvature`` chord lengths from the chord's middle, to the right of the direction of
        travel for a positive value.
    fontsize : float
        [pt].

    Returns
    -------
    Arrow

    See Also
    --------
    block : the blocks the arrows join.
    polyline_arrow : an arrow with corners.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> a = arrow(ax, (0.0, 0.0), (2.0, 0.0), "$u$")
    >>> a.label.get_text(), a.label.xy
    ('$u$', (1.0, 0.0))
    """
    ax = _axes(ax)
    p, q = _point(start, "start"), _point(end, "end")
    text = _text(text, "text", optional=True)
    text_at = as_choice(text_at, "text_at", ("middle", "end", "start"))
    dx, dy = _point(offset, "offset")
    ha = None if ha is None else as_choice(ha, "ha", ("left", "center", "right"))
    va = None if va is None else as_choice(va, "va", ("top", "center", "bottom", "baseline"))
    color = _colour(color, "color")
    linestyle = as_choice(linestyle, "linestyle", ("-", "--", "-.", ":"))
    linewidth = as_scalar(linewidth, "linewidth", positive=True)
    head = as_flag(head, "head")
    curvature = as_scalar(curvature, "curvature")
    fontsize = as_scalar(fontsize, "fontsize", positive=True)
    patch = FancyArrowPatch(tuple(p), tuple(q), arrowstyle="-|>" if head else "-",
                            mutation_scale=4 + 7 * linewidth, shrinkA=0, shrinkB=0,
                            connectionstyle=f"arc3,rad={curvature}", color=color, lw=linewidth,
                            linestyle=linestyle, zorder=2)
    ax.add_patch(patch)
    name = None
    if text:
        anchor = {"middle": (p + q) / 2, "end": q, "start": p}[text_at]
        if text_at == "middle":
            ha, va = ha or "center", va or "bottom"
        else:
            ha, va = ha or "left", va or "center"
        name = _label(ax, tuple(float(v) for v in anchor), text, (dx, dy), ha, va, fontsize,
                      color)
    return Arrow(patch, name)


def polyline_arrow(ax, points, *, color="black", linewidth: float = 1.4,
                   head: bool = True) -> FancyArrowPatch:
    """Draw a signal path through ``points`` (data units) with its head at the last point:
    feedback loops and branches that turn corners.

    Parameters
    ----------
    ax : matplotlib Axes
    points : array_like, shape (m, 2)
        The corners, from the tail (m >= 2).
    color : colour
    linewidth : float
        [pt].
    head : bool
        False draws the path without a head (a branch that joins another path).

    Returns
    -------
    matplotlib.patches.FancyArrowPatch

    See Also
    --------
    arrow : a straight or curved arrow with a label.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> path = polyline_arrow(ax, [(0, 0), (0, 1), (2, 1)])
    >>> path.get_path().vertices[0].tolist()
    [0.0, 0.0]
    """
    from matplotlib.path import Path

    ax = _axes(ax)
    pts = as_array(points, "points", ndim=2, min_size=4)
    if pts.shape[1] != 2:
        raise ValueError(f"points must have shape (m, 2), got {pts.shape}")
    color = _colour(color, "color")
    linewidth = as_scalar(linewidth, "linewidth", positive=True)
    head = as_flag(head, "head")
    patch = FancyArrowPatch(path=Path(pts), arrowstyle="-|>" if head else "-",
                            mutation_scale=4 + 7 * linewidth, color=color, lw=linewidth,
                            zorder=2)
    ax.add_patch(patch)
    return patch


# ---- Figures sized for the book's column ---------------------------------------------------

#: Width of a figure that fills the book's text column [in] at the figures' 100 dpi: the
#: column is 688 CSS px wide in a 1280 px window, and a saved figure's tight bounding box adds
#: about 0.1 in, so a 6.7 in figure is shown at its natural size (scale 1).
COLUMN_WIDTH = 6.7
#: Width of the book's text column [CSS px] in a 1280 px window (sphinx-book-theme 1.3).
COLUMN_PX = 688
#: The smallest text a figure may show at the column width on a desktop [CSS px].
MIN_TEXT_PX = 11.0
#: The font sizes [pt] a chapter gives its figures (``plt.rcParams.update(BOOK_RC)``): at 100
#: dpi and scale 1 the smallest, 9 pt, is 12.5 CSS px.
BOOK_RC = {"figure.dpi": 100, "savefig.dpi": "figure", "font.size": 10.0,
           "axes.titlesize": 10.0, "axes.labelsize": 10.0, "xtick.labelsize": 9.0,
           "ytick.labelsize": 9.0, "legend.fontsize": 9.0, "legend.title_fontsize": 9.0,
           "figure.titlesize": 11.0}
#: The PNG text chunks a book figure carries (read by the book's figure test).
TEXT_KEY, DPI_KEY = "flightlib:smallest-text-pt", "flightlib:dpi"


def panels(n: int, *, ncols: int = 2, height: float = 2.6, width: float = COLUMN_WIDTH,
           **subplot_kw):
    """A pyplot figure of ``n`` panels in rows of at most ``ncols``, as wide as the column.

    A three-panel figure is two rows (two panels, then one); a panel left over in the last
    row is removed. ``height`` is each row's height [in]; ``subplot_kw`` go to
    ``plt.subplots`` (``sharex``, ``width_ratios`` ...; the layout is ``"constrained"``
    unless given).

    Returns
    -------
    (Figure, list of Axes)
        The axes in reading order, ``n`` of them.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, axes = panels(3)
    >>> len(axes), fig.get_size_inches().round(2).tolist()
    (3, [6.7, 5.2])
    """
    import matplotlib.pyplot as plt

    n = as_int(n, "n", low=1, high=12)
    ncols = as_int(ncols, "ncols", low=1, high=4)
    height = as_scalar(height, "height", positive=True)
    width = as_scalar(width, "width", positive=True)
    cols = min(n, ncols)
    rows = -(-n // cols)
    subplot_kw.setdefault("layout", "constrained")
    fig, grid = plt.subplots(rows, cols, figsize=(width, height * rows), squeeze=False,
                             **subplot_kw)
    axes = list(grid.ravel())
    for ax in axes[n:]:
        ax.remove()
    return fig, axes[:n]


def drawn_text_sizes(fig) -> list[float]:
    """Font sizes [pt] of every non-empty text a full draw of ``fig`` draws (tick labels,
    labels, titles, legends, annotations), in drawing order."""
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise TypeError(f"fig must be a matplotlib Figure, got {type(fig).__name__}")
    sizes: list[float] = []
    original = Text.draw

    def draw(self, renderer):
        original(self, renderer)
        if self.get_visible() and self.get_text().strip() and self.get_alpha() != 0:
            sizes.append(float(self.get_fontsize()))

    Text.draw = draw
    try:
        fig.draw_without_rendering()   # a full draw on any canvas, no pixels
    finally:
        Text.draw = original
    return sizes


def text_px(fig, smallest_pt: float | None = None, *, shown_px: float = COLUMN_PX,
            natural_px: float | None = None) -> float:
    """The smallest text of ``fig`` in CSS px when its image is shown ``shown_px`` wide (never
    wider than its natural width, as the book's images): ``pt * dpi / 72 * scale``.
    ``smallest_pt`` defaults to the smallest drawn text, ``natural_px`` to the figure's width."""
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise TypeError(f"fig must be a matplotlib Figure, got {type(fig).__name__}")
    pt = (min(drawn_text_sizes(fig), default=np.inf) if smallest_pt is None
          else as_scalar(smallest_pt, "smallest_pt", positive=True))
    shown_px = as_scalar(shown_px, "shown_px", positive=True)
    natural = (fig.get_figwidth() * fig.dpi if natural_px is None
               else as_scalar(natural_px, "natural_px", positive=True))
    return shown_text_px(pt, fig.dpi, natural, shown_px)


def shown_text_px(pt: float, dpi: float, natural_px: float, shown_px: float) -> float:
    """Text of ``pt`` points in an image drawn at ``dpi``, ``natural_px`` wide, shown
    ``shown_px`` wide (never enlarged, as the book's images): ``pt * dpi / 72 * scale``
    CSS px."""
    pt, dpi = as_scalar(pt, "pt", positive=True), as_scalar(dpi, "dpi", positive=True)
    natural_px = as_scalar(natural_px, "natural_px", positive=True)
    shown_px = as_scalar(shown_px, "shown_px", positive=True)
    return pt * dpi / 72 * min(1.0, shown_px / natural_px)


def text_chunks(fig) -> dict[str, str]:
    """The PNG text chunks of a book figure: its smallest drawn text [pt] and its dpi."""
    return {TEXT_KEY: f"{min(drawn_text_sizes(fig), default=0.0):.2f}",
            DPI_KEY: f"{fig.dpi:g}"}


def book_png(fig, **savefig_kw) -> bytes:
    """``fig`` as PNG bytes (tight bounding box) carrying its smallest drawn text size and
    its dpi in text chunks (`TEXT_KEY`, `DPI_KEY`), which the book's figure test reads."""
    from io import BytesIO

    chunks = text_chunks(fig)        # checks fig
    buffer = BytesIO()
    savefig_kw.setdefault("bbox_inches", "tight")
    fig.savefig(buffer, format="png", metadata=chunks, **savefig_kw)
    return buffer.getvalue()


def show_book_figures() -> None:
    """Show this notebook's pyplot figures as `book_png` images (call it in the setup cell).
    Outside IPython it does nothing."""
    from IPython import get_ipython

    shell = get_ipython()
    if shell is None:
        return
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    # pyplot loads its backend at the first figure, and the inline backend then registers its
    # own PNG formatter: load it now, so that the one registered below is the one used
    plt.close(plt.figure())

    def formatter(fig):
        if not fig.axes and not fig.lines:   # as matplotlib-inline: an empty figure is not shown
            return None
        return book_png(fig)

    shell.display_formatter.formatters["image/png"].for_type(Figure, formatter)
