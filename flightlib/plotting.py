"""Figure helpers shared by the chapters and the explorers.

Every helper draws on an ``ax`` it is given and returns the artists it made, so that a
caller (or an explorer) can update them. None changes global ``rcParams`` or calls
``pyplot``; a chapter decides how its figures are laid out.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import is_color_like

from ._validation import as_array, as_flag, as_int, as_scalar

__all__ = ["PALETTE", "LINESTYLES", "line_cycle", "label", "splane", "stem_lines",
           "mark_unstable_region"]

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
