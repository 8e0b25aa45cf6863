"""Every figure of a chapter at the size a reader sees it: its smallest text in CSS px.

A chapter's figures are PNG images (`flightlib.plotting.show_book_figures`) and the frames of
the explorers' sweeps; each carries, in PNG text chunks, the size [pt] of the smallest text
drawn in it and its dpi. Shown ``shown_px`` wide (the book's column, 688 CSS px in a 1280 px
window; never wider than the image's own width), its smallest text is
``pt * dpi / 72 * shown / natural`` CSS px, which must be at least
`flightlib.plotting.MIN_TEXT_PX`.

    python -m book.figures chapters/04-modes.md [...]     execute each chapter and list them

The book's own test (tests/test_figure_text.py) measures each image's displayed width in
Chromium instead of assuming the column's.
"""

from __future__ import annotations

import base64
import io
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from flightlib.plotting import COLUMN_PX, DPI_KEY, MIN_TEXT_PX, TEXT_KEY, shown_text_px

#: A sweep's frames: base64 PNGs in its JavaScript (with escaped line breaks).
FRAME = re.compile(r"data:image/png;base64,([A-Za-z0-9+/=\\\s]+)")


@dataclass(frozen=True)
class FigureText:
    """One image: where it is, its natural width [px], smallest text [pt] and dpi (None when
    the image carries no chunks: not drawn through the book's helpers)."""

    where: str
    natural_px: int
    smallest_pt: float | None
    dpi: float | None

    def shown_px(self, shown: float = COLUMN_PX) -> float | None:
        """The smallest text [CSS px] with the image shown ``shown`` px wide (at most its own)."""
        if self.smallest_pt is None or self.dpi is None:
            return None
        return shown_text_px(self.smallest_pt, self.dpi, self.natural_px, shown)


def png_text(data: bytes, where: str) -> FigureText:
    """The `FigureText` of PNG bytes."""
    from PIL import Image

    image = Image.open(io.BytesIO(data))
    info = image.info
    pt = float(info[TEXT_KEY]) if TEXT_KEY in info else None
    dpi = float(info[DPI_KEY]) if DPI_KEY in info else None
    return FigureText(where, image.size[0], pt, dpi)


def notebook_figures(nb, name: str) -> list[FigureText]:
    """Every figure of an executed notebook: PNG outputs, and each sweep's first frame."""
    found = []
    for k, cell in enumerate(nb.cells):
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            if "image/png" in data:
                found.append(png_text(base64.b64decode(data["image/png"]), f"{name} cell {k}"))
            html = data.get("text/html", "")
            if isinstance(html, list):
                html = "".join(html)
            frame = FRAME.search(html)
            if frame:
                raw = re.sub(r"[\\\s]", "", frame.group(1))
                found.append(png_text(base64.b64decode(raw), f"{name} cell {k} (sweep)"))
    return found


def problems(figures: list[FigureText], shown: float = COLUMN_PX) -> list[str]:
    """What breaks the rule, one line per figure."""
    out = []
    for fig in figures:
        px = fig.shown_px(shown)
        if px is None:
            out.append(f"{fig.where}: no text-size chunks (draw it with show_book_figures, "
                       f"or as an explorer's sweep)")
        elif px < MIN_TEXT_PX:
            out.append(f"{fig.where}: smallest text {fig.smallest_pt:g} pt at {fig.dpi:g} dpi, "
                       f"{fig.natural_px} px wide, is {px:.1f} CSS px at {shown:g} px "
                       f"(at least {MIN_TEXT_PX:g})")
    return out


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    from book.tooling import execute

    bad = 0
    for chapter in map(Path, argv):
        figures = notebook_figures(execute(chapter), chapter.stem)
        for fig in figures:
            px = fig.shown_px()
            shown = "no chunks" if px is None else f"{px:5.1f} px"
            print(f"{fig.where:40s} {fig.natural_px:5d} px wide  smallest {shown}")
        found = problems(figures)
        bad += len(found)
        print(f"{chapter}: {len(figures)} figures, {len(found)} below {MIN_TEXT_PX:g} px")
        for line in found:
            print("  " + line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
