"""Tables for a chapter: rows of already formatted strings shown as HTML in a notebook.

>>> Table([["phugoid", "0.0489"]], header=["mode", "damping ratio"])
mode     damping ratio
phugoid  0.0489

A :class:`Table` is the last expression of a cell (or passed to ``display``); the notebook shows
its HTML, and its text form (above) is what a terminal and nbval's text comparison see. Wide
tables scroll inside their box in the book (``class="flightlib-table"``, focusable so that the
keyboard can scroll it).
"""

from __future__ import annotations

import html
from collections.abc import Sequence

__all__ = ["Table"]


class Table:
    """An HTML table of strings, with an optional caption above it.

    Parameters
    ----------
    rows : sequence of sequences of str
        The body, one sequence of already formatted cells per row.
    header : sequence of str
        The column headings; every row has as many cells.
    caption : str, optional
        A line above the table saying what it shows.
    """

    def __init__(self, rows: Sequence[Sequence[str]], header: Sequence[str], *,
                 caption: str | None = None):
        if isinstance(header, str) or not isinstance(header, Sequence) or not header:
            raise TypeError(f"header must be a non-empty sequence of strings, got {header!r}")
        if isinstance(rows, str) or not isinstance(rows, Sequence):
            raise TypeError(f"rows must be a sequence of rows, got {type(rows).__name__}")
        if caption is not None and (not isinstance(caption, str) or not caption.strip()):
            raise TypeError(f"caption must be a non-empty string or None, got {caption!r}")
        self.header = [str(h) for h in header]
        self.rows = []
        for k, row in enumerate(rows):
            if isinstance(row, str) or not isinstance(row, Sequence) \
                    or len(row) != len(self.header):
                raise ValueError(f"rows[{k}] must have {len(self.header)} cells, one per "
                                 f"heading, got {row!r}")
            self.rows.append([str(c) for c in row])
        self.caption = caption

    def _repr_html_(self) -> str:
        def cells(row, tag):
            return "".join(f"<{tag}>{html.escape(c)}</{tag}>" for c in row)

        body = "".join(f"<tr>{cells(r, 'td')}</tr>" for r in self.rows)
        caption = f"<caption>{html.escape(self.caption)}</caption>" if self.caption else ""
        return (f'<div class="flightlib-table" tabindex="0"><table>{caption}<thead><tr>'
                f"{cells(self.header, 'th')}</tr></thead><tbody>{body}</tbody></table></div>")

    def __repr__(self) -> str:
        widths = [max(len(r[j]) for r in [self.header, *self.rows])
                  for j in range(len(self.header))]
        lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
                 for r in [self.header, *self.rows]]
        return "\n".join(([self.caption] if self.caption else []) + lines)
