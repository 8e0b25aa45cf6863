"""Grade a folder of handed-in handouts with nbgrader's autograder; write a table of scores.

Run as ``python -m classroom.grade SUBMISSIONS --out scores.csv`` (``make grade
SUBMISSIONS=...``), after ``make student`` has released the handouts, whose nbgrader course
(``build/grading``: the source notebooks, with the hidden tests, and the gradebook) it grades
against. ``SUBMISSIONS`` holds one folder per student with the handouts they hand in, under
their own names::

    SUBMISSIONS/alice/02-random-processes.ipynb
    SUBMISSIONS/bob/02-random-processes.ipynb
    SUBMISSIONS/bob/04-modes.ipynb

A fresh copy of the course (in ``--workdir``, else a temporary folder) gets them in nbgrader's
own layout, ``submitted/<student>/<NN-name>/<NN-name>.ipynb``, and ``nbgrader autograde``
grades each chapter: every submission executed top to bottom in a fresh local kernel (offline,
no container), errors allowed (a cell that raises costs only what depends on it), read-only
cells restored from the course where a student changed them, and deleted check cells put back
(``OverwriteCells.add_missing_cells``). Each exercise's check cell is worth one point; its
hidden test asserts that ``check_answer`` finds the student's value right. A student's deleted
or broken answer cell makes only that exercise's check fail.

The CSV has a row per student: the score of every exercise of the chapters anyone handed in
(empty where the student did not hand that chapter in), the total, the most that student could
have had, and notes (a handout nbgrader could not grade, an unknown file). The table is printed
too. The exit status is 0 whatever the students' notebooks do; only a missing course or an
empty submissions folder is an error.
"""

from __future__ import annotations

import argparse
import csv
import re
import shutil
import sys
import tempfile
from pathlib import Path

from classroom.student import NBGRADER_CONFIG, nbgrader

ROOT = Path(__file__).resolve().parent.parent
GRADE_ID = re.compile(r"check_(?P<chapter>\d+)_(?P<number>\d+)(?P<part>[a-z]?)")
#: Settings on top of the course's for autograding.
AUTOGRADE_CONFIG = """
# classroom.grade: deleted check cells are put back; a chapter's long cells get ten minutes
c.OverwriteCells.add_missing_cells = True
c.Execute.timeout = 600
c.Execute.interrupt_on_timeout = True
"""


def exercise_of(grade_id: str) -> str | None:
    """"2.1" for the check cell ``check_2_1``; None for another cell."""
    m = GRADE_ID.fullmatch(grade_id)
    return f"{int(m['chapter'])}.{int(m['number'])}{m['part']}" if m else None


def _order(exercise: str):
    chapter, rest = exercise.split(".")
    number = re.match(r"\d+", rest)[0]
    return int(chapter), int(number), rest[len(number):]


def lay_out(submissions: Path, work: Path, assignments: set[str]):
    """Copy each ``SUBMISSIONS/<student>/<NN-name>.ipynb`` to nbgrader's layout in ``work``;
    return ``({student: {assignment}}, {student: [notes]})``."""
    handed: dict[str, set[str]] = {}
    notes: dict[str, list[str]] = {}
    for folder in sorted(p for p in submissions.iterdir() if p.is_dir()):
        student = folder.name
        handed[student], notes[student] = set(), []
        for path in sorted(folder.glob("*.ipynb")):
            if path.stem not in assignments:
                notes[student].append(f"{path.name}: not a handout of this course, not graded")
                continue
            target = work / "submitted" / student / path.stem / path.name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, target)
            handed[student].add(path.stem)
        if not handed[student] and not notes[student]:
            notes[student].append("no handout found")
    return handed, notes


def grade(submissions: Path, out: Path, course: Path, workdir: Path | None = None) -> list[dict]:
    """Grade every handed-in handout; write the CSV to ``out`` and return its rows."""
    from nbgrader.api import Gradebook, MissingEntry

    submissions, course = Path(submissions).resolve(), Path(course).resolve()
    if not (course / "gradebook.db").is_file() or not (course / "source").is_dir():
        raise SystemExit(f"no nbgrader course at {str(course)!r}: `make student` releases the "
                         f"handouts and writes it (build/grading)")
    if not submissions.is_dir():
        raise SystemExit(f"no submissions folder {str(submissions)!r}")
    temp = None
    if workdir is None:
        temp = tempfile.TemporaryDirectory(prefix="classroom-grade-")
        work = Path(temp.name)
    else:
        work = Path(workdir).resolve()
        shutil.rmtree(work, ignore_errors=True)
        work.mkdir(parents=True)
    try:
        for part in ("source", "release"):
            if (course / part).is_dir():
                shutil.copytree(course / part, work / part)
        shutil.copyfile(course / "gradebook.db", work / "gradebook.db")
        shutil.copyfile(course / "answers.json", work / "answers.json")
        (work / "nbgrader_config.py").write_text(
            NBGRADER_CONFIG.format(root=str(work), db=str(work / "gradebook.db"))
            + AUTOGRADE_CONFIG)
        assignments = {p.name for p in (work / "source").iterdir() if p.is_dir()}
        handed, notes = lay_out(submissions, work, assignments)
        if not handed:
            raise SystemExit(f"no student folders in {str(submissions)!r} (the layout is "
                             f"SUBMISSIONS/<student>/NN-name.ipynb)")
        chapters = sorted(set().union(*handed.values()))
        env = {"FLIGHTLIB_ANSWERS": str(work / "answers.json"), "MPLBACKEND": "Agg"}
        for chapter in chapters:
            done = nbgrader(work, "autograde", chapter, "--create", "--force", check=False,
                            env=env)
            (work / f"autograde-{chapter}.log").write_text(done.stdout)
            where = (f"log {work / f'autograde-{chapter}.log'}" if temp is None
                     else "--workdir keeps its log")
            print(f"autograded {chapter} (nbgrader exit {done.returncode}; {where})",
                  file=sys.stderr)
        rows = []
        with Gradebook(f"sqlite:///{work / 'gradebook.db'}") as gb:
            exercises = {ch: sorted((e for cell in gb.find_notebook(ch, ch).grade_cells
                                     if (e := exercise_of(cell.name))), key=_order)
                         for ch in chapters}
            columns = sorted((e for ex in exercises.values() for e in ex), key=_order)
            for student in sorted(handed):
                row = {"student": student, **dict.fromkeys(columns, "")}
                total = possible = 0.0
                for chapter in sorted(handed[student]):
                    try:
                        graded = gb.find_submission_notebook(chapter, chapter, student)
                        scores = {exercise_of(g.name): (g.score if g.auto_score is not None
                                                        or g.manual_score is not None else None)
                                  for g in graded.grades}
                    except MissingEntry:
                        scores = {}
                    if all(v is None for v in scores.values()):  # none recorded: it failed
                        notes[student].append(f"{chapter}.ipynb: nbgrader could not grade it "
                                              f"(see autograde-{chapter}.log): 0 points")
                    for ex in exercises[chapter]:
                        score = float(scores.get(ex) or 0.0)
                        row[ex] = f"{score:g}"
                        total += score
                        possible += 1.0
                row.update(total=f"{total:g}", max=f"{possible:g}",
                           notes="; ".join(notes[student]))
                rows.append(row)
    finally:
        if temp is not None:
            temp.cleanup()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fields = ["student", *columns, "total", "max", "notes"]
    with out.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    widths = {k: max(len(k), *(len(str(r[k])) for r in rows)) for k in fields[:-1]}
    print("  ".join(k.ljust(widths[k]) for k in fields[:-1]))
    for r in rows:
        print("  ".join(str(r[k]).ljust(widths[k]) for k in fields[:-1]),
              f"  {r['notes']}" if r["notes"] else "")
    print(f"wrote {out}")
    return rows


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m classroom.grade",
                                     description="Grade handed-in handouts (module docstring).")
    parser.add_argument("submissions", type=Path,
                        help="a folder per student, each with NN-name.ipynb handouts")
    parser.add_argument("--out", type=Path, default=Path("scores.csv"),
                        help="the CSV of scores to write (default scores.csv)")
    parser.add_argument("--course", type=Path, default=ROOT / "build" / "grading",
                        help="the nbgrader course make student wrote (default build/grading)")
    parser.add_argument("--workdir", type=Path, default=None,
                        help="keep nbgrader's course copy here: the autograded notebooks, "
                             "logs and gradebook (default: a temporary folder)")
    args = parser.parse_args(argv)
    grade(args.submissions, args.out, args.course, args.workdir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
