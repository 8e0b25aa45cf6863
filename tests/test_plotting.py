"""Tests of flightlib.plotting's block-diagram helpers, drawn on an Agg figure."""

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from flightlib import plotting


@pytest.fixture
def ax():
    fig = Figure(figsize=(8, 4), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.set_xlim(0, 16)
    ax.set_ylim(-4, 4)
    ax.set_aspect("equal")
    return ax


def _extent(patch):
    box = patch.get_path().get_extents(patch.get_patch_transform())
    return box.x0, box.x1, box.y0, box.y1


@pytest.mark.parametrize("shape", ["round", "square"])
def test_a_box_fills_exactly_its_width_and_height(ax, shape):
    # The outline, rounding pad included, spans centre +- width/2 and +- height/2, and the
    # ports are the mid-points of its sides. The pad enters as a float sum: 1e-12 of the size.
    b = plotting.block(ax, (5.0, 1.0), "$G(s)$", width=3.0, height=1.2, shape=shape)
    ax.figure.canvas.draw()
    assert _extent(b.patch) == pytest.approx((3.5, 6.5, 0.4, 1.6), abs=1e-12)
    assert (b.left, b.right, b.top, b.bottom) == ((3.5, 1.0), (6.5, 1.0), (5.0, 1.6), (5.0, 0.4))
    assert b.label.get_text() == "$G(s)$" and b.label.get_position() == (5.0, 1.0)
    assert b.label.get_fontsize() == plotting.DIAGRAM_FONTSIZE
    assert b.patch.get_zorder() > 2 and b.label.get_zorder() > b.patch.get_zorder()
    assert b.patch in ax.patches


def test_a_summing_junction_is_a_circle_of_diameter_width(ax):
    b = plotting.block(ax, (2.0, -1.0), "Σ", shape="circle", width=0.9, height=5.0)
    assert b.patch.get_radius() == 0.45 and b.patch.center == (2.0, -1.0)
    assert b.height == 0.9 and b.top == (2.0, -0.55) and b.left == (1.55, -1.0)


def test_an_arrow_runs_from_start_to_end_with_its_label(ax):
    # The shaft starts at the tail; matplotlib draws the head's tip back from the end by at
    # most its stroke's mitre, linewidth / (2 sin(head half-angle)) with half-angle
    # atan(0.2/0.4) for "-|>" (head_width 0.2, head_length 0.4 of the mutation scale).
    a = plotting.arrow(ax, (1.0, 0.0), (7.0, 0.0), "$u$", linewidth=1.4)
    ax.figure.canvas.draw()
    path = a.patch.get_path().vertices
    assert tuple(path[0]) == pytest.approx((1.0, 0.0), abs=1e-12)
    pt_per_unit = ax.transData.transform((1, 0))[0] - ax.transData.transform((0, 0))[0]
    pt_per_unit *= 72 / ax.figure.dpi
    mitre = 1.4 / (2 * np.sin(np.arctan(0.5))) / pt_per_unit
    tip = path[np.argmax(path[:, 0])]
    assert 7.0 - mitre <= tip[0] <= 7.0 and tip[1] == pytest.approx(0.0, abs=1e-9)
    assert a.label.get_text() == "$u$" and a.label.xy == (4.0, 0.0)
    assert a.label.xyann == (0.0, 4.0) and a.label.get_ha() == "center"
    assert a.label.get_va() == "bottom"


def test_arrow_label_at_the_end_and_a_plain_curved_line(ax):
    a = plotting.arrow(ax, (0.0, 0.0), (2.0, 2.0), "V", text_at="end", offset=(3, -2),
                       color="C3", linestyle="--", head=False, curvature=0.3)
    ax.figure.canvas.draw()
    assert a.label.xy == (2.0, 2.0) and a.label.xyann == (3.0, -2.0)
    assert a.label.get_ha() == "left" and a.label.get_va() == "center"
    assert a.patch.get_arrowstyle().__class__.__name__ == "Curve"    # "-": no head
    # arc3 with rad = 0.3: one quadratic Bezier from start to end whose control point lies
    # 0.3 chord lengths from the chord's middle, to the right of the direction of travel
    # (below this up-right chord); rounding only (1e-12)
    path = a.patch.get_path()
    assert path.codes.tolist() == [1, 3, 3]                      # MOVETO, CURVE3, CURVE3
    start, control, end = path.vertices
    right = np.array([1.0, -1.0]) / np.sqrt(2)
    assert tuple(start) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert tuple(end) == pytest.approx((2.0, 2.0), abs=1e-12)
    assert (control - (1.0, 1.0)) @ right == pytest.approx(0.3 * np.sqrt(8), abs=1e-12)
    plain = plotting.arrow(ax, (0.0, 1.0), (3.0, 1.0))
    assert plain.label is None


def test_a_polyline_arrow_passes_through_its_corners(ax):
    pts = [(1.0, -2.0), (1.0, 2.0), (5.0, 2.0), (5.0, 3.0)]
    p = plotting.polyline_arrow(ax, pts)
    ax.figure.canvas.draw()
    v = p.get_path().vertices
    assert np.allclose(v[:3], pts[:3], rtol=0, atol=1e-12)
    assert v[3][0] == 5.0 and 2.9 < v[3][1] <= 3.0                 # the head ends the last leg
    assert p.get_arrowstyle().__class__.__name__ == "CurveFilledB"


def test_refusals(ax):
    with pytest.raises(ValueError, match="xy"):
        plotting.block(ax, (1.0, 2.0, 3.0), "S")
    with pytest.raises(ValueError, match="shape"):
        plotting.block(ax, (1.0, 2.0), "S", shape="hexagon")
    with pytest.raises(ValueError, match="text_at"):
        plotting.arrow(ax, (0, 0), (1, 0), "u", text_at="top")
    with pytest.raises(ValueError, match="points"):
        plotting.polyline_arrow(ax, [(0.0, 0.0, 1.0), (1.0, 1.0, 1.0)])
    with pytest.raises(TypeError, match="ax"):
        plotting.arrow("an axes", (0, 0), (1, 0))


# ---- figures sized for the column ---------------------------------------------------------

def test_panels_reflow_into_rows_of_two_as_wide_as_the_column():
    import matplotlib.pyplot as plt

    from flightlib.plotting import COLUMN_WIDTH, panels

    fig, axes = panels(3, height=2.0)
    try:
        assert len(axes) == 3 and len(fig.axes) == 3          # the fourth cell is removed
        assert fig.get_size_inches().tolist() == [COLUMN_WIDTH, 4.0]
        rows = sorted({round(ax.get_position().y0, 3) for ax in axes}, reverse=True)
        assert len(rows) == 2
    finally:
        plt.close(fig)


def test_drawn_text_sizes_counts_only_what_is_drawn():
    from matplotlib.figure import Figure

    from flightlib.plotting import drawn_text_sizes

    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], label="a")
    ax.legend(fontsize=7.5)
    ax.text(0.5, 0.5, "hidden", fontsize=3, visible=False)
    ax.text(0.5, 0.5, "   ", fontsize=4)
    ax.set_xlabel("x", fontsize=9)
    sizes = drawn_text_sizes(fig)
    assert min(sizes) == 7.5 and 9.0 in sizes and 3.0 not in sizes and 4.0 not in sizes


def test_book_png_carries_the_smallest_text_and_the_rule_scales_with_width():
    import io

    from matplotlib.figure import Figure
    from PIL import Image

    from flightlib.plotting import DPI_KEY, TEXT_KEY, book_png, text_px

    fig = Figure(figsize=(13.76, 3), dpi=100)   # twice the column: shown at half size
    ax = fig.subplots()
    ax.set_title("t", fontsize=11)
    ax.tick_params(labelsize=12)
    info = Image.open(io.BytesIO(book_png(fig))).info
    assert float(info[TEXT_KEY]) == 11.0 and float(info[DPI_KEY]) == 100.0
    assert text_px(fig, shown_px=688) == pytest.approx(11 * 100 / 72 / 2)
    assert text_px(fig, shown_px=5000) == pytest.approx(11 * 100 / 72)   # never enlarged


def test_show_book_figures_makes_the_notebook_show_book_pngs():
    import io

    from IPython.core.interactiveshell import InteractiveShell
    from matplotlib.figure import Figure
    from PIL import Image

    from flightlib.plotting import TEXT_KEY, show_book_figures

    shell = InteractiveShell.instance()
    try:
        show_book_figures()
        fig = Figure()
        fig.subplots().set_xlabel("x", fontsize=8.5)
        png = shell.display_formatter.formatters["image/png"](fig)
        assert float(Image.open(io.BytesIO(png)).info[TEXT_KEY]) == 8.5
        assert shell.display_formatter.formatters["image/png"](Figure()) is None   # empty
    finally:
        InteractiveShell.clear_instance()
