"""The student edition (``make student``): chapters without their solutions, still runnable.

The fast tests (in ``make unit``) build every handout in a temporary folder and check that no
solution survives (neither its code cells nor its prose), that every exercise statement is kept
with an empty answer cell after it, and that the rest of the chapter is unchanged. Executing six
handouts takes minutes, so ``make student-check`` executes the handouts it wrote, each in a
fresh kernel, and then runs this file with ``FLIGHTLIB_STUDENT_EXECUTED`` pointing at them:
every code cell must have run without an error.
"""

from __future__ import annotations

import os
from pathlib import Path

import jupytext
import nbformat
import pytest

from classroom.student import END, START, solution_code, strip_solutions, write_handouts
from tests.helpers import CHAPTERS

EXECUTED = os.environ.get("FLIGHTLIB_STUDENT_EXECUTED")


def _solution_prose(notebook) -> list[str]:
    """The Markdown lines inside solutions (long enough to be recognisable)."""
    lines, inside = [], False
    for cell in notebook.cells:
        if cell.cell_type != "markdown":
            continue
        for line in cell.source.splitlines():
            if START.match(line.strip()):
                inside = True
            elif END.match(line.strip()):
                inside = False
            elif inside and len(line.strip()) > 25 and not line.startswith(":"):
                lines.append(line.strip())
    return lines


@pytest.fixture(scope="module")
def handouts(tmp_path_factory):
    out = tmp_path_factory.mktemp("student")
    return dict(zip(CHAPTERS, write_handouts(out, CHAPTERS), strict=True))


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_handout_has_no_solution(handouts, chapter):
    original = jupytext.read(chapter, fmt="md:myst")
    handout = nbformat.read(handouts[chapter], as_version=4)
    text = "\n".join(cell.source for cell in handout.cells)
    code = solution_code(original)
    for source in code:
        assert source.strip() not in text, f"solution code in the handout:\n{source}"
        for line in source.splitlines():  # no line of it either, unless the chapter has it too
            outside = "\n".join(c.source for c in original.cells if c.source != source)
            if len(line.strip()) > 20 and line.strip() not in outside:
                assert line.strip() not in text, f"solution line in the handout: {line}"
    for line in _solution_prose(original):
        assert line not in text, f"solution prose in the handout: {line}"
    assert "solution-start" not in text and "solution-end" not in text
    assert "{solution}" not in text
    assert not any(cell.get("outputs") for cell in handout.cells if cell.cell_type == "code")


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_handout_keeps_statements_and_the_rest(handouts, chapter):
    original = jupytext.read(chapter, fmt="md:myst")
    handout = nbformat.read(handouts[chapter], as_version=4)
    exercises = sum(cell.source.count("{exercise}") for cell in original.cells)
    cells = handout.cells
    answers = [k for k, c in enumerate(cells) if c.source.startswith("**Your answer**")]
    solutions = sum(bool(START.match(line.strip())) for c in original.cells
                    if c.cell_type == "markdown" for line in c.source.splitlines())
    assert len(answers) == solutions <= exercises
    for k in answers:  # an empty code cell for the answer follows each placeholder
        assert cells[k + 1].cell_type == "code" and cells[k + 1].source == ""
    statements = [c.source for c in cells if c.source.startswith("**Exercise")
                  or "\n**Exercise" in c.source]
    assert sum(s.count("**Exercise") for s in statements) == exercises
    # the chapter's own code cells are all there, in order and unchanged
    kept = [c.source for c in cells if c.cell_type == "code" and c.source]
    solution_cells = set(solution_code(original))
    expected = [c.source for c in original.cells
                if c.cell_type == "code" and c.source and c.source not in solution_cells]
    assert kept == expected


def _nb(*cells):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(s) if kind == "md" else nbformat.v4.new_code_cell(s)
                for kind, s in cells]
    return nb


def test_strip_handles_colon_fences_and_shared_cells():
    nb = _nb(("md", "Intro.\n\n:::{exercise} Two\n:label: ex-2\nDo it.\n:::\n\n"
                    ":::{solution-start} ex-2\n:class: dropdown\n:::\nThe answer is 42."),
             ("code", "answer = 42"),
             ("md", "More of it.\n:::{solution-end}\n:::\n\nAfter the exercise."),
             ("code", "print('kept')"))
    out = strip_solutions(nb)
    sources = [c.source for c in out.cells]
    assert "answer = 42" not in sources and not any("42" in s or "More of it" in s
                                                    for s in sources)
    assert sources[0].startswith("Intro.") and "**Exercise (ex-2): Two**\n\nDo it." in sources[0]
    assert sources[1:4] == ["**Your answer** to exercise `ex-2`:", "", "After the exercise."]
    assert sources[4] == "print('kept')"


@pytest.mark.parametrize("broken", [
    "```{solution-start} ex\n```\nno end", "```{solution-end}\n```"])
def test_strip_refuses_unbalanced_solutions(broken):
    with pytest.raises(ValueError, match="solution"):
        strip_solutions(_nb(("md", broken)))


@pytest.mark.skipif(not EXECUTED, reason="run `make student-check` (executes every handout)")
@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_handout_executes_top_to_bottom(chapter):
    executed = Path(EXECUTED) / f"{chapter.stem}.ipynb"
    assert executed.exists(), f"{executed} was not executed"
    nb = nbformat.read(executed, as_version=4)
    assert nb.metadata.get("flightlib", {}).get("edition") == "student"
    code = [c for c in nb.cells if c.cell_type == "code" and c.source.strip()]
    assert code and all(c.execution_count for c in code), "a code cell did not run"
    errors = [o for c in code for o in c.outputs if o.output_type == "error"]
    assert not errors, f"{chapter.name}: {errors[0].ename}: {errors[0].evalue}"
