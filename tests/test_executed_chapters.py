"""What the book's execution of the chapters produced: no warnings on stderr, and numbers a
reader can read (no numpy reprs, no raw 17-digit floats).

Run by ``make test`` after ``make book`` (marker ``book``: it reads the built book, uses no
browser). myst-nb keeps each executed chapter in ``build/_build/jupyter_execute/chapters/``. A
warning printed there (by numpy, scipy, matplotlib, ...) fails the test. That the chapters are
deterministic is ``make nbval``'s job: it executes each chapter again and compares every
output with these notebooks (``python -m book.tooling compare``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import nbformat
import pytest

from tests.helpers import BUILD, CHAPTERS

EXECUTED = Path(os.environ.get("FLIGHTLIB_BOOK_HTML", BUILD / "_build" / "html")
                ).parent / "jupyter_execute" / "chapters"
pytestmark = pytest.mark.book


def _executed(chapter: Path):
    path = EXECUTED / f"{chapter.stem}.ipynb"
    if not path.exists():
        pytest.fail(f"{path} does not exist: run `make book` first (make test does)")
    return nbformat.read(path, as_version=4)


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_prints_no_warnings(chapter):
    stderr = [(i, out.text.strip()) for i, cell in enumerate(_executed(chapter).cells)
              if cell.cell_type == "code" for out in cell.get("outputs", [])
              if out.output_type == "stream" and out.name == "stderr" and out.text.strip()]
    assert not stderr, f"{chapter.name} wrote to stderr: " + "; ".join(
        f"cell {i}: {text[:200]}" for i, text in stderr[:3])


#: What a reader should not see in an output: a numpy scalar's repr (``np.float64(0.5)``), and
#: a float printed with all its digits (15 or more after the point: Python's repr of a float
#: that is not short), where a rounded value was meant.
NUMPY_REPR = re.compile(r"\bnp\.(?:float|int|uint|complex|bool)\w*\(")
RAW_FLOAT = re.compile(r"(?<![\w.])-?\d+\.\d{15,}")


def _texts(cell):
    for out in cell.get("outputs", []):
        if out.output_type == "stream":
            yield out.text
        elif "data" in out and "text/plain" in out.data:
            yield out.data["text/plain"]


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_outputs_show_rounded_numbers_not_numpy_reprs(chapter):
    found = [(i, m.group(0)) for i, cell in enumerate(_executed(chapter).cells)
             if cell.cell_type == "code" for text in _texts(cell)
             for m in [*NUMPY_REPR.finditer(text), *RAW_FLOAT.finditer(text)]]
    assert not found, f"{chapter.name}: " + "; ".join(f"cell {i}: {s}" for i, s in found[:8])
