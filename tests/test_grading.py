"""The classroom's answers and grading, end to end on a made-up chapter (``make grade-check``,
also run by ``make student-check``).

``tests/data/classroom/09-drill.md`` is a small chapter as the book writes one: a setup cell, a
figure, and three exercises, two of whose solutions record their result with
``check.answer``. The module executes it as the book build does (recording its ledger), makes
its handout with ``python -m classroom.student`` (released by nbgrader, executed), and then:

* the handout's answers (``answers.json``) equal what the solutions print, entry by entry, and
  every exercise whose solution calls ``check.answer`` has one, numbered as the book numbers it;
* the handout says how to start, numbers its exercises "Exercise 9.M: title", shows the text's
  figure before anyone runs it, and each check says "no answer yet";
* answered with the solutions' own code every check says "right", and with each value 10 % off
  "too high" or "too low";
* a stale or missing ledger stops ``make student`` with what to do;
* ``python -m classroom.grade`` grades four made-up submissions (right, wrong, one whose answer
  cell raises, one with cells deleted), and a fifth that is not a notebook at all, and writes
  each one's expected score per exercise; none stops the run.

Each step starts Jupyter kernels (about a minute in all), so ``make unit`` skips the module; the
environment variable ``FLIGHTLIB_CLASSROOM_TESTS=1`` (the make targets above) runs it.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import jupytext
import nbformat
import pytest

from classroom.student import exercise_numbers, solution_answers, solution_code, solution_filled
from flightlib.answers import answer_text
from tests.helpers import ROOT

pytestmark = pytest.mark.skipif(not os.environ.get("FLIGHTLIB_CLASSROOM_TESTS"),
                                reason="starts kernels: run `make grade-check`")

DRILL = Path(__file__).parent / "data" / "classroom" / "09-drill.md"
PRINTED = re.compile(r"Answer to exercise (?P<exercise>\S+): (?P<value>\S+)")


def _run(*args, env=None, check=True):
    done = subprocess.run([sys.executable, *args], cwd=ROOT, env={**os.environ, **(env or {})},
                          capture_output=True, text=True, timeout=900)
    if check:
        assert done.returncode == 0, f"{args} failed:\n{done.stdout}\n{done.stderr}"
    return done


def printed_answers(executed) -> dict[str, str]:
    """``{"9.1": "1.73205"}``: the "Answer to exercise N.M: value" lines of an executed
    notebook's outputs."""
    found = {}
    for cell in executed.cells:
        for out in cell.get("outputs", []):
            text = out.get("text", "") or out.get("data", {}).get("text/plain", "")
            for m in PRINTED.finditer(text):
                found[m["exercise"]] = m["value"]
    return found


def verdicts(executed) -> list[str]:
    """The text of every ``check_answer`` verdict in an executed notebook, in order."""
    found = []
    for cell in executed.cells:
        for out in cell.get("outputs", []):
            text = out.get("text", "") or out.get("data", {}).get("text/plain", "")
            found += [v.strip() for v in re.findall(r"Exercise \S+: [a-z ]+", text)]
    return found


def with_ten_percent_off(nb):
    """After each check cell, a cell checking the same answer times 1.1."""
    cells = []
    for cell in nb.cells:
        cells.append(cell)
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id", "")
        if grade_id.startswith("check_"):
            ex = grade_id[len("check_"):].replace("_", ".", 1)
            cells.append(nbformat.v4.new_code_cell(
                f'check_answer("{ex}", answer_{grade_id[6:]} * 1.1)'))
    nb.cells = cells
    return nb


@pytest.fixture(scope="module")
def drill(tmp_path_factory):
    root = tmp_path_factory.mktemp("classroom")
    chapter = root / "chapters" / DRILL.name
    chapter.parent.mkdir()
    shutil.copyfile(DRILL, chapter)
    executed = root / "executed" / "09-drill.ipynb"
    # as the book build executes a chapter: the ledger folder set, the chapter's folder the cwd
    _run("-m", "book.tooling", "execute", str(chapter), str(executed),
         env={"FLIGHTLIB_LEDGER_DIR": str(root / "ledger")})
    _run("-m", "classroom.student", "--ledger", str(root / "ledger"), "--course",
         str(root / "grading"), str(root / "student"), str(chapter))
    return {"root": root, "chapter": chapter, "source": jupytext.read(chapter, fmt="md:myst"),
            "executed": nbformat.read(executed, as_version=4),
            "handout": nbformat.read(root / "student" / "09-drill.ipynb", as_version=4),
            "answers": json.loads((root / "student" / "answers.json").read_text())["answers"]}


def execute(nb, folder: Path, name: str):
    """Execute a notebook in ``folder`` (where answers.json is) and return it executed."""
    path = folder / name
    nbformat.write(nb, path)
    _run("-m", "classroom.student", "--execute-one", str(path), str(path), str(folder))
    return nbformat.read(path, as_version=4)


def test_each_answer_is_what_its_solution_prints(drill):
    printed = printed_answers(drill["executed"])
    assert printed and set(printed) == set(drill["answers"])
    for exercise, entry in drill["answers"].items():
        assert answer_text(entry["value"]) == entry["printed"] == printed[exercise]
        assert entry["chapter"] == "09-drill" and entry["reason"]
    assert drill["answers"]["9.1"]["figures"] == 3 and drill["answers"]["9.3"]["rtol"] == 0.01


def test_every_recorded_exercise_has_an_answer_numbered_as_the_book(drill):
    numbers = exercise_numbers(drill["source"], 9)
    assert numbers == {"ex-09-half": "9.1", "ex-09-why": "9.2", "ex-09-area": "9.3"}
    recorded = solution_answers(drill["source"])
    assert recorded == {"ex-09-half": ["9.1"], "ex-09-area": ["9.3"]}
    for label, ids in recorded.items():
        assert all(re.sub("[a-z]$", "", ex) == numbers[label] for ex in ids)
    assert set(drill["answers"]) == {ex for ids in recorded.values() for ex in ids}


def test_the_handout_says_how_to_start_and_shows_its_figures(drill):
    cells = drill["handout"].cells
    text = "\n".join(c.source for c in cells)
    assert cells[0].source.startswith("# A drill chapter")
    start = cells[1].source
    assert start.startswith("## How to start") and "setup cell" in start.lower()
    assert 'check_answer("9.1", value)' in start and "09-drill.ipynb" in start
    setup = next(k for k, c in enumerate(cells) if c.cell_type == "code")
    assert "for_chapter(" in cells[setup].source and "Setup cell" in cells[setup - 1].source
    for heading in ("### Exercise 9.1: The half-power frequency",
                    "### Exercise 9.2: Why the gain falls", "### Exercise 9.3: The area"):
        assert heading in text
    assert "ex-09" not in text and "{exercise}" not in text
    # no solution: its code, its prose, its hidden tests, its printed answers
    for source in solution_code(drill["source"]):
        assert source.strip() not in text
    assert "brentq" not in text and "integrates fast changes" not in text
    assert "HIDDEN TESTS" not in text and "BEGIN SOLUTION" not in text
    outputs = json.dumps([c.get("outputs", []) for c in cells])
    assert "Answer to exercise" not in outputs and "1.73" not in outputs
    # executed: the figure is there, every code cell ran, each check says "no answer yet"
    code = [c for c in cells if c.cell_type == "code" and c.source.strip()]
    assert all(c.execution_count for c in code)
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for c in code for o in c.outputs)
    assert verdicts(drill["handout"]) == ["Exercise 9.1: no answer yet",
                                          "Exercise 9.3: no answer yet"]
    # the template a student completes, and the read-only check after it
    for ex in ("9_1", "9_3"):
        k = next(k for k, c in enumerate(cells)
                 if c.metadata.get("nbgrader", {}).get("grade_id") == f"answer_{ex}")
        assert f"answer_{ex} = None  # your value" in cells[k].source
        assert ("to 3 significant figures" if ex == "9_1" else "within 1 %") in cells[k].source
        check = cells[k + 1]
        assert check.metadata["nbgrader"]["grade"] and check.metadata["nbgrader"]["points"] == 1
        assert check.metadata["editable"] is False and check.metadata["deletable"] is False
        assert f'check_answer("{ex.replace("_", ".")}", answer_{ex})' in check.source


def test_answered_with_the_solutions_it_is_right_and_ten_percent_off_is_not(drill):
    nb = with_ten_percent_off(solution_filled(drill["handout"], drill["source"],
                                              answers=drill["answers"]))
    got = verdicts(execute(nb, drill["root"] / "student", "key.ipynb"))
    assert got[0::2] == ["Exercise 9.1: right", "Exercise 9.3: right"]
    assert all(v.split(": ")[1] in ("too high", "too low") for v in got[1::2]) and len(got) == 4


def test_a_stale_or_missing_ledger_stops_make_student(drill, tmp_path):
    args = ["-m", "classroom.student", "--course", str(tmp_path / "grading"),
            str(tmp_path / "student"), str(drill["chapter"])]
    done = _run(*args[:2], "--ledger", str(tmp_path / "none"), *args[2:], check=False)
    assert done.returncode != 0 and "make book" in done.stderr
    stale = tmp_path / "stale"
    shutil.copytree(drill["root"] / "ledger", stale)
    data = json.loads((stale / "09-drill.json").read_text())
    (stale / "09-drill.json").write_text(json.dumps({**data, "fingerprint": "0" * 64}))
    done = _run(*args[:2], "--ledger", str(stale), *args[2:], check=False)
    assert done.returncode != 0 and "other code" in done.stderr and "make book" in done.stderr


def _submissions(drill, folder: Path) -> None:
    handout, source = drill["handout"], drill["source"]

    def cell(nb, grade_id):
        return next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id")
                    == grade_id)

    right = solution_filled(handout, source, answers=drill["answers"])
    wrong = solution_filled(handout, source, factor=1.1, answers=drill["answers"])
    raises = solution_filled(handout, source, answers=drill["answers"])
    cell(raises, "answer_9_1").source = "answer_9_1 = 1.73 / 0  # raises ZeroDivisionError"
    deleted = solution_filled(handout, source, answers=drill["answers"])
    deleted.cells = [c for c in deleted.cells if c.metadata.get("nbgrader", {}).get("grade_id")
                     not in ("answer_9_1", "check_9_3")]
    for student, nb in (("right", right), ("wrong", wrong), ("raises", raises),
                        ("deleted", deleted)):
        (folder / student).mkdir(parents=True)
        nbformat.write(nb, folder / student / "09-drill.ipynb")
    # beyond the four: a file that is not a notebook, and one under another name
    (folder / "garbled").mkdir()
    (folder / "garbled" / "09-drill.ipynb").write_text('{"not": "a notebook"')
    (folder / "right" / "notes.ipynb").write_text(nbformat.writes(right))


def test_grading_scores_each_submission_and_none_stops_the_run(drill, tmp_path):
    _submissions(drill, tmp_path / "submitted")
    out = tmp_path / "scores.csv"
    done = _run("-m", "classroom.grade", str(tmp_path / "submitted"), "--out", str(out),
                "--course", str(drill["root"] / "grading"), "--workdir", str(tmp_path / "work"))
    with out.open() as f:
        rows = {r["student"]: r for r in csv.DictReader(f)}
    table = {s: (r["9.1"], r["9.3"], r["total"], r["max"]) for s, r in rows.items()}
    assert table == {"right": ("1", "1", "2", "2"), "wrong": ("0", "0", "0", "2"),
                     "raises": ("0", "1", "1", "2"), "deleted": ("0", "1", "1", "2"),
                     "garbled": ("0", "0", "0", "2")}, done.stdout + done.stderr
    assert "could not grade" in rows["garbled"]["notes"]
    assert "notes.ipynb: not a handout" in rows["right"]["notes"]
    assert not any(rows[s]["notes"] for s in ("wrong", "raises", "deleted"))
    assert out.read_text().splitlines()[0] == "student,9.1,9.3,total,max,notes"
    # the deleted check cell was put back by nbgrader and graded; the broken cell's error is
    # in the autograded notebook, and the run went on to the next cell
    log = (tmp_path / "work" / "autograde-09-drill.log").read_text()
    assert "check_9_3" in log
    graded = nbformat.read(tmp_path / "work" / "autograded" / "raises" / "09-drill" /
                           "09-drill.ipynb", as_version=4)
    errors = [o.ename for c in graded.cells for o in c.get("outputs", [])
              if o.output_type == "error"]
    assert errors[:1] == ["ZeroDivisionError"]
