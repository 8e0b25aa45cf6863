"""The student edition (``make student``): chapters without their solutions, numbered as the
book numbers them, with answer and check cells, still runnable.

The fast tests (in ``make unit``) build every handout's source form in a temporary folder (no
ledger read, no kernel) and check that no solution survives (neither its code cells nor its
prose), that every exercise statement is kept under its book number, "Exercise N.M: title", with
the answer cells after it, that each solution's ``check.answer`` names its own exercise, that the
first cell says how to start, and that the rest of the chapter is unchanged.

After ``make book`` (the ``book`` mark, run by ``make browser``): each answer the book build
recorded in its ledger equals what its solution printed in the book's executed notebook, and
every solution that calls ``check.answer`` has its entries.

``make student`` releases and executes every handout (minutes), so ``make student-check`` runs
this file with ``FLIGHTLIB_STUDENT_EXECUTED`` pointing at ``build/student``: every code cell
ran without an error, each check says "no answer yet", ``answers.json`` is the ledger's, and
each handout answered with its solutions' own code (executed again) gets "right" for every
answer, and "too high" or "too low" for each value times 1.1.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import jupytext
import nbformat
import pytest

import classroom.student as student
from classroom.student import END, START, solution_code, strip_solutions, write_handouts
from flightlib.answers import answer_text
from tests.helpers import BUILD, CHAPTERS

EXECUTED = os.environ.get("FLIGHTLIB_STUDENT_EXECUTED")
LEDGER = BUILD / "ledger"
BOOK_EXECUTED = BUILD / "_build" / "jupyter_execute" / "chapters"
PRINTED = re.compile(r"Answer to exercise (?P<exercise>\S+): (?P<value>\S+)")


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


def _grade_id(cell) -> str:
    return cell.metadata.get("nbgrader", {}).get("grade_id", "")


def _outputs_text(cell) -> str:
    return "".join(o.get("text", "") or o.get("data", {}).get("text/plain", "")
                   for o in cell.get("outputs", []))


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
    for k in answers:  # a code cell for the answer follows each placeholder: empty, or a template
        after = cells[k + 1]
        assert after.cell_type == "code"
        assert after.source == "" or _grade_id(after).startswith("answer_"), after.source
    # the chapter's own code cells are all there, in order and unchanged (the answer and check
    # cells, which carry nbgrader's metadata, are the handout's own)
    kept = [c.source for c in cells if c.cell_type == "code" and c.source and not _grade_id(c)]
    solution_cells = set(solution_code(original))
    expected = [c.source for c in original.cells
                if c.cell_type == "code" and c.source and c.source not in solution_cells]
    assert kept == expected


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_exercises_are_numbered_as_the_book_prints_them(handouts, chapter):
    """sphinx-exercise numbers a chapter's exercises N.1, N.2, ... in the order of its blocks."""
    original = jupytext.read(chapter, fmt="md:myst")
    text = "\n".join(c.source for c in nbformat.read(handouts[chapter], as_version=4).cells)
    n = student.chapter_number(chapter)
    titles = re.findall(r"^```\{exercise\}\s*(.*)$", "\n".join(c.source for c in original.cells),
                        flags=re.M)
    headings = re.findall(r"^### Exercise (\d+\.\d+): (.*)$", text, flags=re.M)
    assert headings == [(f"{n}.{m}", t.strip()) for m, t in enumerate(titles, start=1)]
    assert "**Exercise (" not in text and not re.search(r"Exercise \(?ex-", text)
    # each solution's check.answer names its own exercise, as the book numbers it
    numbers = student.exercise_numbers(original, n)
    for label, ids in student.solution_answers(original).items():
        assert all(re.sub("[a-z]$", "", ex) == numbers[label] for ex in ids), (label, ids)


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_first_cell_says_how_to_start(handouts, chapter):
    cells = nbformat.read(handouts[chapter], as_version=4).cells
    assert cells[0].source.startswith("# ")  # the chapter's title stays on top
    start = cells[1].source
    assert start.startswith("## How to start")
    for words in ("Run the setup cell first", "answer cells", "check_answer(",
                  "too high", "too low", f"`{chapter.stem}.ipynb`"):
        assert words in start, words
    setup = next(k for k, c in enumerate(cells) if c.cell_type == "code")
    assert "for_chapter(" in cells[setup].source
    assert cells[setup - 1].source.startswith("**Setup cell**")


def _nb(*cells):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(s) if kind == "md" else nbformat.v4.new_code_cell(s)
                for kind, s in cells]
    return nb


def test_strip_handles_colon_fences_and_shared_cells():
    nb = _nb(("md", "# Title\n\nIntro.\n\n:::{exercise} One\n:label: ex-1\nFirst.\n:::\n\n"
                    ":::{exercise} Two\n:label: ex-2\nDo it.\n:::\n\n"
                    ":::{solution-start} ex-2\n:class: dropdown\n:::\nThe answer is 42."),
             ("code", "answer = 42\ncheck.answer('7.2', answer, rtol=0.01, reason='two figures')"),
             ("md", "More of it.\n:::{solution-end}\n:::\n\nAfter the exercise."),
             ("code", "print('kept')"))
    answers = {"7.2": {"value": 42.0, "rtol": 0.01, "atol": 0.0, "reason": "two figures",
                       "printed": "42", "chapter": "07-x"}}
    out = strip_solutions(nb, 7, answers, handout="07-x.ipynb")
    sources = [c.source for c in out.cells]
    assert "answer = 42" not in sources and not any("The answer is" in s or "More of it" in s
                                                    for s in sources)
    assert sources[0] == "# Title" and sources[1].startswith("## How to start")
    assert sources[2].startswith("Intro.") and "### Exercise 7.1: One\n\nFirst." in sources[2]
    assert "### Exercise 7.2: Two\n\nDo it." in sources[2]
    assert sources[3] == "**Your answer** to exercise 7.2:"
    assert sources[4].splitlines()[1] == "answer_7_2 = None  # your value for exercise 7.2: " \
                                         "checked within 1 %"
    assert out.cells[4].metadata.nbgrader["solution"] is True
    assert sources[5].splitlines()[2] == 'check_answer("7.2", answer_7_2)'
    assert out.cells[5].metadata.nbgrader["grade"] is True
    assert sources[6:] == ["After the exercise.", "**Setup cell** — run it first (Shift+Enter): "
                           "every other cell needs what it imports and defines.", "print('kept')"]


def test_strip_refuses_an_answer_of_another_exercise_or_one_not_recorded():
    nb = _nb(("md", "```{exercise} One\n:label: ex-1\nDo it.\n```\n"
                    "```{solution-start} ex-1\n```"),
             ("code", "check.answer('7.2', 1.0, rtol=0.01, reason='r')"),
             ("md", "```{solution-end}\n```"))
    with pytest.raises(ValueError, match="must be the book's, 7.1"):
        strip_solutions(nb, 7, {"7.2": {}})
    nb.cells[1].source = "check.answer('7.1', 1.0, rtol=0.01, reason='r')"
    with pytest.raises(ValueError, match="make book"):
        strip_solutions(nb, 7, {})


@pytest.mark.parametrize("broken", [
    "```{solution-start} ex\n```\nno end", "```{solution-end}\n```"])
def test_strip_refuses_unbalanced_solutions(broken):
    with pytest.raises(ValueError, match="solution"):
        strip_solutions(_nb(("md", broken)))


def _printed(nb) -> dict[str, str]:
    return {m["exercise"]: m["value"] for c in nb.cells for m in PRINTED.finditer(_outputs_text(c))}


@pytest.mark.book
@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_recorded_answers_are_what_the_solutions_print(chapter):
    """The ledger's answers (what ``make student`` ships) against the "Answer to exercise N.M:
    value" lines of the book's executed notebook, rounded as printed; and every solution that
    calls ``check.answer`` has its entries, under its own exercise's number."""
    ledger = json.loads((LEDGER / f"{chapter.stem}.json").read_text())
    recorded = ledger.get("answers", {})
    executed = nbformat.read(BOOK_EXECUTED / f"{chapter.stem}.ipynb", as_version=4)
    printed = _printed(executed)
    assert set(recorded) == set(printed)
    for exercise, entry in recorded.items():
        assert answer_text(entry["value"]) == entry["printed"] == printed[exercise], exercise
        assert entry["rtol"] > 0 or entry["atol"] > 0
    original = jupytext.read(chapter, fmt="md:myst")
    numbers = student.exercise_numbers(original, student.chapter_number(chapter))
    for label, literal in student.solution_answers(original).items():
        mine = {ex for ex in recorded if re.sub("[a-z]$", "", ex) == numbers[label]}
        assert mine and set(literal) <= mine, f"{label}: no recorded answer"
    owners = {numbers[label] for label in student.solution_answers(original)}
    assert {re.sub("[a-z]$", "", ex) for ex in recorded} <= owners


needs_executed = pytest.mark.skipif(not EXECUTED, reason="run `make student-check` "
                                                         "(make student executes every handout)")


@needs_executed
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
    # the figures are there before a student runs anything; no answer is given away
    assert any("image/png" in o.get("data", {}) for c in code for o in c.outputs)
    text = "".join(_outputs_text(c) for c in code)
    assert "Answer to exercise" not in text
    checks = [c for c in code if _grade_id(c).startswith("check_")]
    for cell in checks:
        assert "no answer yet" in _outputs_text(cell), cell.source
    assert "HIDDEN TESTS" not in "".join(c.source for c in code)


@needs_executed
def test_answers_file_is_the_ledgers():
    from flightlib.checks import read_answers

    shipped = json.loads((Path(EXECUTED) / "answers.json").read_text())["answers"]
    assert shipped == read_answers(LEDGER)


@needs_executed
@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_answered_with_the_solutions_code_every_check_is_right(chapter, tmp_path):
    """The handout answered with the solutions' own code (``check.answer`` rewritten to assign
    the value), executed in a fresh kernel beside answers.json: every check says "right"; a
    check of each value times 1.1 says "too high" or "too low"."""
    import shutil
    import subprocess
    import sys

    handout = nbformat.read(Path(EXECUTED) / f"{chapter.stem}.ipynb", as_version=4)
    answers = json.loads((Path(EXECUTED) / "answers.json").read_text())["answers"]
    original = jupytext.read(chapter, fmt="md:myst")
    filled = student.solution_filled(handout, original, answers=answers)
    checks = [c for c in filled.cells if _grade_id(c).startswith("check_")]
    if not checks:
        pytest.skip(f"{chapter.stem} has no recorded answer")
    cells = []
    for cell in filled.cells:
        cells.append(cell)
        if _grade_id(cell).startswith("check_"):
            var = "answer_" + _grade_id(cell)[len("check_"):]
            ex = _grade_id(cell)[len("check_"):].replace("_", ".", 1)
            cells.append(nbformat.v4.new_code_cell(f'check_answer("{ex}", {var} * 1.1)'))
    filled.cells = cells
    shutil.copyfile(Path(EXECUTED) / "answers.json", tmp_path / "answers.json")
    path = tmp_path / f"{chapter.stem}.ipynb"
    nbformat.write(filled, path)
    subprocess.run([sys.executable, "-m", "classroom.student", "--execute-one", str(path),
                    str(path), str(tmp_path)], check=True, timeout=1800)
    done = nbformat.read(path, as_version=4)
    verdicts = [re.findall(r"Exercise (\S+): ([a-z ]+?)(?: \(|$)", _outputs_text(c), flags=re.M)
                for c in done.cells if c.cell_type == "code"
                and (_grade_id(c).startswith("check_") or "* 1.1)" in c.source)]
    flat = [v for found in verdicts for v in found]
    assert len(flat) == 2 * len(checks), flat
    assert all(v == "right" for _, v in flat[0::2]), flat
    assert all(v in ("too high", "too low") for _, v in flat[1::2]), flat
