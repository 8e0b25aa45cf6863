"""The student edition: each chapter as a handout to hand in, with the solutions taken out.

Run as ``python -m classroom.student OUTDIR CHAPTER.md ...`` (what ``make student`` does):

* ``OUTDIR/NN-name.ipynb``, one handout per chapter, executed top to bottom (so its figures are
  there before a student runs anything), and ``OUTDIR/answers.json``, the answers a student's
  ``check_answer("N.M", value)`` compares with (`flightlib.answers`);
* ``build/grading/`` (``--course``), the lecturer's nbgrader course the handouts were released
  from: ``source/``, ``release/``, ``gradebook.db`` and ``nbgrader_config.py``, which
  ``python -m classroom.grade`` grades handed-in handouts against.

A chapter writes each solution with sphinx-exercise's gated syntax::

    ```{solution-start} ex-01-repeated
    :class: dropdown
    ```
    prose and code cells of the solution
    ```{solution-end}
    ```

jupytext reads the chapter into cells; the two directives sit inside Markdown cells, and the
code cells between them are the solution's. Everything from a ``{solution-start}`` line to
the end of its ``{solution-end}`` directive is removed (Markdown text and code cells alike). The
exercise statement before it is kept, as a Markdown heading "Exercise N.M: title" numbered as
the book numbers it (sphinx-exercise: N is the chapter's ``NN-`` prefix, M the exercise's place
among the chapter's ``{exercise}`` blocks), and in the solution's place come a Markdown cell
that names the exercise and the answer cells:

* for each answer the solution records with ``check.answer("N.M", value, rtol=...)`` (the
  book build writes it to the ledger, ``build/ledger/NN-name.json``), a cell for the student's
  work pre-filled with ``answer_N_M = None  # ...``, and after it a read-only check cell,
  ``check_answer("N.M", answer_N_M)``, which says right / too high / too low. The pair is
  nbgrader's: the first a solution cell, the second an autograded test cell worth one point,
  whose hidden test (kept in the course, not in the handout) asserts the verdict is right;
* for an exercise with no recorded answer (a derivation, a discussion), one empty code cell.

A first Markdown cell says how to start, and a Markdown line before the chapter's setup cell
(its first code cell, the one that calls ``for_chapter``) names it. The HTML book is built
from the chapters themselves and keeps its solutions behind their toggles.

The recorded answers must come from the chapters' current code: a chapter whose ledger is
missing, or was recorded from other code cells (its ``fingerprint``; the book's own check,
``book/_ext/flightlib_ledger.py``), stops ``make student`` with what to do (``make book``).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

FENCE = r"(?P<fence>`{3,}|:{3,})"
START = re.compile(FENCE + r"\{solution-start\}\s*(?P<label>\S*)")
END = re.compile(FENCE + r"\{solution-end\}")
EXERCISE = re.compile(FENCE + r"\{exercise\}\s*(?P<title>.*)")
EXERCISE_ID = re.compile(r"\d+\.\d+[a-z]?")


def _close_directive(lines: list[str], k: int, fence: str) -> int:
    """Index of the line after the directive opened at ``lines[k]`` (its closing fence).

    The gated directives have options but no body, so the first line that is the bare fence
    closes them; without one (a malformed chapter) only the opening line is consumed.
    """
    for j in range(k + 1, len(lines)):
        if lines[j].strip() == fence:
            return j + 1
    return k + 1


NUMBERED = re.compile(r"(?P<chapter>\d+)-")
CHECK_ANSWER = re.compile(r"""check\.answer\(\s*(?P<q>["'])(?P<exercise>[^"']+)(?P=q)""")
#: What the first cell of a handout says, with the chapter's setup cell and file filled in.
HOW_TO_START = """\
## How to start

This is the student edition of the chapter: the exercises are here, their solutions are not.
The figures of the text were drawn when the handout was made; running a cell draws its figure
again.

1. **Run the setup cell first**: the code cell marked **Setup cell** below, the chapter's
   first code cell, which imports the library{check}. Every other cell needs it;
   *Run → Run All Cells* runs everything from the top.
2. **Write your work in the answer cells** after each exercise ("Your answer to exercise ...");
   add cells below an answer cell if you need more room.
3. **Check a numerical answer** with `check_answer("{example}", value)`: it says whether your
   value is *right* (within the exercise's stated tolerance), or only whether it is *too high* or
   *too low*. For the exercises with a numerical result the answer cell already has the line
   to complete, `answer_{example_var} = None`, and the read-only cell after it checks it; it
   says "no answer yet" until you replace `None` with your value, in the units the exercise
   asks for.{answers_note}
4. **Hand in this file**, `{handout}`, saved, with your answers in it (do not rename it). Each
   exercise with a checked answer is worth one point; a cell you delete or break costs only
   that exercise.
"""


def chapter_number(chapter) -> int:
    """The chapter's number as the book prints it: the ``NN-`` of its file name."""
    m = NUMBERED.match(Path(chapter).name)
    if not m:
        raise ValueError(f"chapter file {str(chapter)!r} is not named NN-name.md")
    return int(m["chapter"])


def _var(exercise: str) -> str:
    """``answer_2_1`` for "2.1", ``answer_4_3b`` for "4.3b"."""
    return "answer_" + exercise.replace(".", "_")


def _exercise_labels(notebook) -> list[str]:
    """The labels of the chapter's ``{exercise}`` blocks, in the book's order ("" if none)."""
    labels = []
    for cell in notebook.cells:
        if cell.cell_type != "markdown":
            continue
        lines = cell.source.splitlines()
        for k, line in enumerate(lines):
            m = EXERCISE.match(line.strip())
            if m:
                end = _close_directive(lines, k, m["fence"])
                body = lines[k + 1:end - 1]
                labels.append(next((b.split(":", 2)[2].strip() for b in body
                                    if b.startswith(":label:")), ""))
    return labels


def exercise_numbers(notebook, number: int) -> dict[str, str]:
    """``{label: "N.M"}``: each exercise's number as sphinx-exercise prints it in the book."""
    return {label: f"{number}.{m}"
            for m, label in enumerate(_exercise_labels(notebook), start=1) if label}


def solution_answers(notebook) -> dict[str, list[str]]:
    """``{solution label: ["2.1", ...]}`` for each solution whose code calls ``check.answer``:
    the exercises it names as string literals, in the order of the calls (an empty list when it
    builds the number, ``check.answer(f"2.2{part}", ...)``: the ledger then has them)."""
    found: dict[str, list[str]] = {}
    for inside, cell in solution_cells(notebook):
        if "check.answer(" in cell.source:
            ids = found.setdefault(inside, [])
            for m in CHECK_ANSWER.finditer(cell.source):
                if m["exercise"] not in ids:
                    ids.append(m["exercise"])
    return found


def recorded_answers(notebook, number: int, answers: dict) -> dict[str, list[str]]:
    """``{solution label: ["2.3a", "2.3b"]}``: the answers each solution recorded, from the
    ledger's entries of its exercise (``answers``) and the literal names in its code, sorted."""
    numbers = exercise_numbers(notebook, number)
    out = {}
    for label, literal in solution_answers(notebook).items():
        own = numbers.get(label)
        ids = set(literal) | {ex for ex in answers if own and re.sub(r"[a-z]$", "", ex) == own}
        out[label] = sorted(ids, key=lambda ex: (len(ex), ex))
    return out


def _plain_exercises(text: str, numbers: dict[str, str]) -> str:
    """Write each ``{exercise}`` directive as a Markdown heading, "Exercise N.M: title", and its
    statement, which Jupyter renders (in the book sphinx-exercise numbers and boxes it; a
    notebook would show the raw fence)."""
    lines, out, k = text.splitlines(), [], 0
    while k < len(lines):
        m = EXERCISE.match(lines[k].strip())
        if not m:
            out.append(lines[k])
            k += 1
            continue
        end = _close_directive(lines, k, m["fence"])
        body = lines[k + 1:end - 1] if end > k + 1 else []
        label = next((b.split(":", 2)[2].strip() for b in body if b.startswith(":label:")), "")
        body = [b for b in body if not re.match(r":\w[\w-]*:", b)]
        title = m["title"].strip()
        name = numbers.get(label, "")
        out.append(f"### Exercise{f' {name}' if name else ''}{f': {title}' if title else ''}")
        while body and not body[0].strip():
            body = body[1:]
        out.extend(["", *body])
        k = end
    return "\n".join(out)


def _nbgrader(grade_id: str, *, solution=False, grade=False, locked=False, points=None):
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": 3,
            "solution": solution, "task": False}
    if points is not None:
        meta["points"] = points
    return meta


def _answer_cells(exercise: str, recorded: list[str], answers: dict):
    """The cells in a solution's place: a Markdown line naming the exercise, then for each
    recorded answer nbgrader's pair (the student's answer cell, the read-only check cell), or
    for an exercise without one an empty code cell."""
    import nbformat

    name = f"exercise {exercise}" if exercise else "the exercise above"
    cells = [nbformat.v4.new_markdown_cell(f"**Your answer** to {name}:")]
    if not recorded:
        cells.append(nbformat.v4.new_code_cell(""))
        return cells
    from flightlib.answers import tolerance_text  # the wording of check_answer's verdicts

    for ex in recorded:
        var, entry = _var(ex), answers.get(ex)
        tolerance = (": checked " + tolerance_text(float(entry["rtol"]), float(entry["atol"]),
                                                    entry.get("figures")) if entry else "")
        what = f"your value for exercise {ex}" + (f" (part {ex[-1]})" if ex[-1].isalpha() else "")
        work = nbformat.v4.new_code_cell(
            f"# Your work for exercise {ex}; then give the result the exercise asks for, a "
            f"number in its units.\n"
            f"{var} = None  # {what}{tolerance}\n"
            "### BEGIN SOLUTION\n### END SOLUTION")
        work.metadata["nbgrader"] = _nbgrader(var, solution=True)
        check = nbformat.v4.new_code_cell(
            "from flightlib.answers import check_answer\n\n"
            f'check_answer("{ex}", {var})\n'
            "### BEGIN HIDDEN TESTS\n"
            f'assert check_answer("{ex}", {var}).right, "exercise {ex}: not right"\n'
            "### END HIDDEN TESTS")
        check.metadata["nbgrader"] = _nbgrader(var.replace("answer_", "check_"), grade=True,
                                               locked=True, points=1)
        cells += [work, check]
    return cells


def strip_solutions(notebook, number: int | None = None, answers: dict | None = None,
                    handout: str = "the handout"):
    """Return a copy of a chapter notebook without its solutions (see the module docstring).

    ``number`` is the chapter's number (`chapter_number`), from which its exercises are
    numbered; ``answers`` the recorded answers (`flightlib.checks.read_answers`), whose
    exercises get answer and check cells. Raises ``ValueError`` on a ``{solution-start}``
    without its ``{solution-end}``, or the reverse, so that a malformed chapter cannot leak a
    solution into the handout, and on a solution whose ``check.answer`` names another exercise
    than its own, or whose answer was not recorded.
    """
    import copy

    import nbformat

    strict, answers = answers is not None, answers or {}
    numbers = exercise_numbers(notebook, number) if number is not None else {}
    recorded = recorded_answers(notebook, number, answers) if number is not None else {}
    for label, ids in recorded.items():
        own = numbers.get(label)
        if strict and not ids:
            raise ValueError(f"solution {label!r} calls check.answer but the ledger has no "
                             f"answer to exercise {own}: run `make book` first")
        for ex in ids:
            if own is not None and re.sub(r"[a-z]$", "", ex) != own:
                raise ValueError(f"solution {label!r} (exercise {own} in the book) records "
                                 f"check.answer({ex!r}): the number must be the book's, {own}")
            if strict and ex not in answers:
                raise ValueError(f"solution {label!r} records check.answer({ex!r}) but the "
                                 f"ledger has no answer {ex}: run `make book` first")
    out = copy.deepcopy(notebook)
    cells = []
    inside: str | None = None  # the label of the open solution
    for cell in notebook.cells:
        if cell.cell_type != "markdown":
            if inside is None:
                kept = copy.deepcopy(cell)
                if kept.cell_type == "code":
                    kept.outputs, kept.execution_count = [], None
                cells.append(kept)
            continue
        lines = cell.source.splitlines()
        kept_lines: list[str] = []
        k = 0
        while k < len(lines):
            line = lines[k]
            if inside is None and (m := START.match(line.strip())):
                inside = m["label"] or ""
                k = _close_directive(lines, k, m["fence"])
                continue
            if m := END.match(line.strip()):
                if inside is None:
                    raise ValueError(f"{{solution-end}} without a {{solution-start}}: {line!r}")
                k = _close_directive(lines, k, m["fence"])
                if "\n".join(kept_lines).strip():
                    cells.append(nbformat.v4.new_markdown_cell("\n".join(kept_lines).strip()))
                kept_lines = []
                ids = recorded.get(inside, [])
                cells.extend(_answer_cells(numbers.get(inside, inside and f"`{inside}`"),
                                           ids, answers))
                inside = None
                continue
            if inside is None:
                kept_lines.append(line)
            k += 1
        if "\n".join(kept_lines).strip():
            kept = copy.deepcopy(cell)
            kept.source = "\n".join(kept_lines).strip()
            cells.append(kept)
    for cell in cells:
        if cell.cell_type == "markdown":
            cell.source = _plain_exercises(cell.source, numbers)
    if inside is not None:
        raise ValueError(f"solution {inside!r} has no {{solution-end}}")
    if number is not None:
        cells = _with_how_to_start(cells, number, answers, handout)
    out.cells = cells
    out.metadata.pop("jupytext", None)
    out.metadata["flightlib"] = {"edition": "student", **({"chapter": number} if number else {})}
    return out


def _with_how_to_start(cells, number: int, answers: dict, handout: str):
    """The first cell, "How to start", and the line that names the setup cell before it."""
    import nbformat

    own = [k for k, c in enumerate(cells) if c.cell_type == "code" and "nbgrader" not in c.metadata]
    setup = next((k for k in own if "for_chapter(" in cells[k].source), own[0] if own else None)
    mine = sorted((ex for ex, e in answers.items()
                   if EXERCISE_ID.fullmatch(ex) and int(ex.split(".")[0]) == number),
                  key=lambda ex: (int(re.match(r"\d+\.(\d+)", ex)[1]), ex))
    example = mine[0] if mine else f"{number}.1"
    check = (" and makes the chapter's checker" if setup is not None
             and "for_chapter(" in cells[setup].source else "")
    note = ("" if mine else "\n   (No exercise of this chapter has a recorded numerical answer "
            "yet.)")
    text = HOW_TO_START.format(check=check, example=example, example_var=example.replace(".", "_"),
                               answers_note=note, handout=handout)
    first = nbformat.v4.new_markdown_cell(text)
    first.metadata["flightlib"] = {"role": "how-to-start"}
    if setup is not None:
        marker = nbformat.v4.new_markdown_cell(
            "**Setup cell** — run it first (Shift+Enter): every other cell needs what it "
            "imports and defines.")
        marker.metadata["flightlib"] = {"role": "setup-marker"}
        cells = [*cells[:setup], marker, *cells[setup:]]
    # the title stays on top, in a cell of its own; "How to start" comes right after it
    if cells and cells[0].cell_type == "markdown" and cells[0].source.startswith("# "):
        title, _, rest = cells[0].source.partition("\n")
        head = [nbformat.v4.new_markdown_cell(title)]
        if rest.strip():
            cells[0].source = rest.strip()
            return [*head, first, *cells]
        return [*head, first, *cells[1:]]
    return [first, *cells]


def solution_cells(notebook):
    """``(label, cell)`` for each code cell of a chapter notebook that lies inside an
    exercise's solution (between a ``{solution-start}`` and its ``{solution-end}``); ``label``
    is the solution's ``{solution-start}`` label."""
    inside = None
    for cell in notebook.cells:
        if cell.cell_type == "code":
            if inside is not None:
                yield inside, cell
            continue
        for line in cell.source.splitlines():
            if m := START.match(line.strip()):
                inside = m["label"] or ""
            elif END.match(line.strip()):
                inside = None


def solution_code_cells(notebook) -> list:
    """The code cells of a chapter notebook that lie inside an exercise's solution."""
    return [cell for _, cell in solution_cells(notebook)]


def solution_code(notebook) -> list[str]:
    """The sources of the code cells that lie inside solutions of a chapter notebook."""
    return [cell.source for cell in solution_code_cells(notebook) if cell.source.strip()]


def solution_filled(handout, chapter_notebook, factor: float = 1.0, answers: dict | None = None):
    """The handout answered with the solutions' own code (an answer key): each solution's code
    cells go into its first answer cell, with ``check.answer(...)`` rewritten to assign
    ``answer_N_M`` the value (times ``factor``); the other answer cells of the solution are left
    to it. ``answers`` (the ledger's) names the answers a solution records under a number it
    builds. Returns a new notebook."""
    import copy

    out = copy.deepcopy(handout)
    code: dict[str, list[str]] = {}
    for inside, cell in solution_cells(chapter_notebook):
        if cell.source.strip():
            code.setdefault(inside, []).append(cell.source)
    number = int(handout.metadata.get("flightlib", {}).get("chapter", 0)) or None
    recorded = recorded_answers(chapter_notebook, number, answers or {}) if number else {}
    first_of = {ids[0]: label for label, ids in recorded.items() if ids}
    shim = ("def _answer(exercise, value, **_):  # check.answer, rewritten to assign the value\n"
            f"    globals()['answer_' + exercise.replace('.', '_')] = value * {factor!r}\n"
            "    return value\n\n\n")
    for cell in out.cells:
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id", "")
        if not grade_id.startswith("answer_"):
            continue
        exercise = grade_id[len("answer_"):].replace("_", ".", 1)
        if exercise in first_of:
            body = "\n\n".join(code[first_of[exercise]])
            cell.source = shim + re.sub(r"\bcheck\.answer\(", "_answer(", body)
        else:
            cell.source = f"# {grade_id} is set by the solution's code above"
    return out


def write_handouts(outdir: Path, chapters: list[Path], answers: dict | None = None) -> list[Path]:
    """Write ``outdir/<stem>.ipynb``, each chapter without its solutions, in nbgrader's source
    form (the hidden tests and solution markers still in); return the paths. With
    ``answers=None`` the ledger is not read (the answer cells then say no tolerance)."""
    import jupytext
    import nbformat

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for chapter in chapters:
        name = f"{Path(chapter).stem}.ipynb"
        handout = strip_solutions(jupytext.read(chapter, fmt="md:myst"), chapter_number(chapter),
                                  answers, handout=name)
        target = outdir / name
        nbformat.write(handout, target)
        written.append(target)
    return written


def current_answers(ledger: Path, chapters: list[Path]) -> dict:
    """The recorded answers of ``chapters`` from the ledger folder, after checking that each
    chapter's ledger exists and was recorded from its current code cells (the book's own
    staleness check, `flightlib_ledger.chapter_ledgers`); ``SystemExit`` saying what to do."""
    from flightlib.checks import read_answers

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "book" / "_ext"))
    from flightlib_ledger import chapter_ledgers
    from sphinx.errors import ExtensionError

    if not Path(ledger).is_dir():
        raise SystemExit(f"no ledger folder {str(ledger)!r}: the answers a student checks come "
                         f"from the book build's ledger. Run `make book` first.")
    for chapter in chapters:
        chapter = Path(chapter).resolve()
        try:
            chapter_ledgers(Path(ledger), [f"{chapter.parent.name}/{chapter.stem}"],
                            chapter.parent.parent)
        except ExtensionError as err:
            raise SystemExit(f"make student: {err} (`make book` brings the ledger up to date; "
                             f"the handouts' answers must come from the current solutions)"
                             ) from None
    stems = {Path(c).stem for c in chapters}
    return {ex: e for ex, e in read_answers(Path(ledger)).items() if e["chapter"] in stems}


#: The course's nbgrader configuration (``nbgrader_config.py``); ``classroom.grade`` adds its own
#: settings for autograding on top of it.
NBGRADER_CONFIG = """\
# The nbgrader course of the student handouts, written by `make student` (classroom/student.py).
c = get_config()  # noqa: F821
c.CourseDirectory.root = {root!r}
c.CourseDirectory.course_id = "flight-in-a-turbulent-atmosphere"
c.CourseDirectory.db_url = "sqlite:///" + {db!r}
# an answer cell is released as written (the template a student completes): its solution
# region is empty, and the stub that replaces it is an empty line
c.ClearSolutions.code_stub = {{"python": ""}}
c.ClearSolutions.text_stub = ""
"""


def nbgrader(course: Path, *args: str, check: bool = True,
             env: dict | None = None) -> subprocess.CompletedProcess:
    """Run ``nbgrader ARGS`` in the course folder, whose ``nbgrader_config.py`` it reads; returns
    the completed process with its log in ``stdout``."""
    full_env = {**os.environ, **(env or {})}
    full_env.pop("FLIGHTLIB_LEDGER_DIR", None)
    # nbgrader runs `alembic` (its gradebook's migrations) from PATH: the venv's, not activated
    full_env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), full_env.get("PATH", "")])
    done = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course, env=full_env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=7200)
    if check and done.returncode:
        raise SystemExit(f"nbgrader {' '.join(args)} failed:\n{done.stdout[-4000:]}")
    return done


def release(course: Path, outdir: Path, chapters: list[Path], answers: dict) -> list[Path]:
    """Lay out the nbgrader course (source notebooks, ``answers.json``, configuration), release
    each chapter with ``nbgrader generate_assignment`` (checksums, read-only check cells, the
    hidden tests out), and copy the released handouts and ``answers.json`` to ``outdir``."""
    course, outdir = Path(course).resolve(), Path(outdir).resolve()
    shutil.rmtree(course, ignore_errors=True)
    course.mkdir(parents=True)
    (course / "nbgrader_config.py").write_text(
        NBGRADER_CONFIG.format(root=str(course), db=str(course / "gradebook.db")))
    table = json.dumps({"answers": answers}, indent=1, sort_keys=True)
    (course / "answers.json").write_text(table)
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / "answers.json").write_text(table)
    written = []
    for chapter in chapters:
        stem = Path(chapter).stem
        write_handouts(course / "source" / stem, [chapter], answers)
        nbgrader(course, "generate_assignment", stem, "--create", "--force")
        target = outdir / f"{stem}.ipynb"
        shutil.copyfile(course / "release" / stem / f"{stem}.ipynb", target)
        written.append(target)
    return written


def _kernel_env() -> dict:
    """A handout's kernel environment: figures drawn (no ``MPLBACKEND=Agg``), nothing recorded
    to the book's ledger."""
    return {k: v for k, v in os.environ.items()
            if k not in ("MPLBACKEND", "FLIGHTLIB_LEDGER_DIR")}


def execute_handout(handout: Path, out: Path, cwd: Path) -> Path:
    """Execute a handout top to bottom in a fresh kernel (IPC transport), working directory
    ``cwd``, and write it to out. The outputs of cells the book shows without theirs
    (``remove-output``: the live explorers, whose widgets need a running kernel) are dropped."""
    import nbclient
    import nbformat
    from jupyter_client.manager import KernelManager

    nb = nbformat.read(handout, as_version=4)
    saved = dict(os.environ)
    os.environ.clear()
    os.environ.update(_kernel_env())
    try:
        with tempfile.TemporaryDirectory(prefix="kernel-ipc-") as sockets:
            km = KernelManager(kernel_name="python3", transport="ipc",
                               ip=str(Path(sockets) / "kernel"))
            try:
                nbclient.NotebookClient(nb, km=km, timeout=600, kernel_name="python3",
                                        resources={"metadata": {"path": str(cwd)}}).execute()
            finally:
                if km.has_kernel:
                    km.shutdown_kernel(now=True)
    finally:
        os.environ.clear()
        os.environ.update(saved)
    for cell in nb.cells:
        if cell.cell_type == "code" and "remove-output" in cell.metadata.get("tags", []):
            cell.outputs = []
    out.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, out)
    return out


def _execute_all(handouts: list[Path], outdir: Path, cwd: Path | None = None) -> None:
    import resource
    import time

    def children_cpu() -> float:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime

    for handout in handouts:  # one process per handout: no kernel outlives its notebook
        wall, cpu = time.perf_counter(), children_cpu()
        target = outdir / Path(handout).name
        subprocess.run([sys.executable, "-m", "classroom.student", "--execute-one", str(handout),
                        str(target), str(cwd or Path(handout).resolve().parent)],
                       check=True, timeout=1800)
        print(f"executed {handout}: {time.perf_counter() - wall:.1f} s wall, "
              f"{children_cpu() - cpu:.1f} s CPU")


def main(argv: list[str]) -> int:
    import argparse

    if argv[:1] == ["--execute-one"] and len(argv) == 4:
        execute_handout(Path(argv[1]), Path(argv[2]), cwd=Path(argv[3]))
        return 0
    root = Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(prog="python -m classroom.student",
                                     description="The student handouts (module docstring).")
    parser.add_argument("--execute", action="store_true",
                        help="only execute the given handouts (.ipynb) into OUTDIR")
    parser.add_argument("--ledger", type=Path, default=root / "build" / "ledger",
                        help="the book build's ledger folder (default build/ledger)")
    parser.add_argument("--course", type=Path, default=None,
                        help="the nbgrader course to write (default: grading/ beside OUTDIR)")
    parser.add_argument("--no-execute", action="store_true",
                        help="write the handouts without executing them")
    parser.add_argument("outdir", type=Path)
    parser.add_argument("inputs", nargs="+", type=Path)
    args = parser.parse_args(argv)
    if args.execute:
        _execute_all(args.inputs, args.outdir)
        return 0
    answers = current_answers(args.ledger, args.inputs)
    course = args.course or args.outdir.resolve().parent / "grading"
    handouts = release(course, args.outdir, args.inputs, answers)
    for path in handouts:
        print(f"wrote {path}")
    print(f"wrote {args.outdir / 'answers.json'} ({len(answers)} answers) and the nbgrader "
          f"course {course}")
    if not args.no_execute:
        _execute_all(handouts, args.outdir, cwd=args.outdir.resolve())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
