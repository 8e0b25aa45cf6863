"""The student edition: each chapter as a notebook with the exercise solutions taken out.

Run as ``python -m classroom.student OUTDIR CHAPTER.md ...`` (what ``make student`` does) or
``python -m classroom.student --execute OUTDIR HANDOUT.ipynb ...`` to execute written handouts.

A chapter writes each solution with sphinx-exercise's gated syntax::

    ```{solution-start} ex-01-repeated
    :class: dropdown
    ```
    prose and code cells of the solution
    ```{solution-end}
    ```

jupytext reads the chapter into cells; the two directives sit inside Markdown cells, and the
code cells between them are the solution's. Everything from a ``{solution-start}`` line to
the end of its ``{solution-end}`` directive is removed (Markdown text and code cells alike), the
exercise statement before it is kept (as plain Markdown, which a notebook renders, instead of
the ``{exercise}`` directive), and in its place come a Markdown cell that names the
exercise and an empty code cell for the answer. Outputs are not written: the handout is for the
student to run. The HTML book is built from the chapters themselves and keeps its solutions
behind their toggles.
"""

from __future__ import annotations

import re
import sys
import tempfile
from pathlib import Path

FENCE = r"(?P<fence>`{3,}|:{3,})"
START = re.compile(FENCE + r"\{solution-start\}\s*(?P<label>\S*)")
END = re.compile(FENCE + r"\{solution-end\}")
EXERCISE = re.compile(FENCE + r"\{exercise\}\s*(?P<title>.*)")


def _close_directive(lines: list[str], k: int, fence: str) -> int:
    """Index of the line after the directive opened at ``lines[k]`` (its closing fence).

    The gated directives have options but no body, so the first line that is the bare fence
    closes them; without one (a malformed chapter) only the opening line is consumed.
    """
    for j in range(k + 1, len(lines)):
        if lines[j].strip() == fence:
            return j + 1
    return k + 1


def _plain_exercises(text: str) -> str:
    """Write each ``{exercise}`` directive as plain Markdown, which Jupyter renders.

    (In the book sphinx-exercise numbers and boxes it; a notebook would show the raw fence.)
    """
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
        out.append(f"**Exercise{f' ({label})' if label else ''}{f': {title}' if title else ''}**")
        while body and not body[0].strip():
            body = body[1:]
        out.extend(["", *body])
        k = end
    return "\n".join(out)


def _answer_cells(label: str):
    import nbformat

    name = f"exercise `{label}`" if label else "the exercise above"
    return [nbformat.v4.new_markdown_cell(f"**Your answer** to {name}:"),
            nbformat.v4.new_code_cell("")]


def strip_solutions(notebook):
    """Return a copy of a chapter notebook without its solutions (see the module docstring).

    Raises ``ValueError`` on a ``{solution-start}`` without its ``{solution-end}``, or the
    reverse, so that a malformed chapter cannot leak a solution into the handout.
    """
    import copy

    import nbformat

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
                cells.extend(_answer_cells(inside))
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
            cell.source = _plain_exercises(cell.source)
    if inside is not None:
        raise ValueError(f"solution {inside!r} has no {{solution-end}}")
    out.cells = cells
    out.metadata.pop("jupytext", None)
    out.metadata["flightlib"] = {"edition": "student"}
    return out


def solution_code_cells(notebook) -> list:
    """The code cells of a chapter notebook that lie inside an exercise's solution (between a
    ``{solution-start}`` and its ``{solution-end}``)."""
    found, inside = [], False
    for cell in notebook.cells:
        if cell.cell_type == "code":
            if inside:
                found.append(cell)
            continue
        for line in cell.source.splitlines():
            if START.match(line.strip()):
                inside = True
            elif END.match(line.strip()):
                inside = False
    return found


def solution_code(notebook) -> list[str]:
    """The sources of the code cells that lie inside solutions of a chapter notebook."""
    return [cell.source for cell in solution_code_cells(notebook) if cell.source.strip()]


def write_handouts(outdir: Path, chapters: list[Path]) -> list[Path]:
    """Write ``outdir/<stem>.ipynb``, the student edition of each chapter; return the paths."""
    import jupytext
    import nbformat

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for chapter in chapters:
        handout = strip_solutions(jupytext.read(chapter, fmt="md:myst"))
        target = outdir / f"{Path(chapter).stem}.ipynb"
        nbformat.write(handout, target)
        written.append(target)
    return written


def execute_handout(handout: Path, out: Path, cwd: Path) -> Path:
    """Execute a handout top to bottom in a fresh kernel (IPC transport) and write it to out."""
    import nbclient
    import nbformat
    from jupyter_client.manager import KernelManager

    nb = nbformat.read(handout, as_version=4)
    with tempfile.TemporaryDirectory(prefix="kernel-ipc-") as sockets:
        km = KernelManager(kernel_name="python3", transport="ipc",
                           ip=str(Path(sockets) / "kernel"))
        try:
            nbclient.NotebookClient(nb, km=km, timeout=600, kernel_name="python3",
                                    resources={"metadata": {"path": str(cwd)}}).execute()
        finally:
            if km.has_kernel:
                km.shutdown_kernel(now=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, out)
    return out


def main(argv: list[str]) -> int:
    if len(argv) >= 3 and argv[0] == "--execute":
        import resource
        import subprocess
        import time

        def children_cpu() -> float:
            usage = resource.getrusage(resource.RUSAGE_CHILDREN)
            return usage.ru_utime + usage.ru_stime

        outdir = Path(argv[1])
        for handout in argv[2:]:  # one process per handout: no kernel outlives its notebook
            wall, cpu = time.perf_counter(), children_cpu()
            subprocess.run([sys.executable, "-m", "classroom.student", "--execute-one", handout,
                            str(outdir / Path(handout).name)], check=True, timeout=1200)
            print(f"executed {handout}: {time.perf_counter() - wall:.1f} s wall, "
                  f"{children_cpu() - cpu:.1f} s CPU")
        return 0
    if len(argv) == 3 and argv[0] == "--execute-one":
        root = Path(__file__).resolve().parent.parent
        execute_handout(Path(argv[1]), Path(argv[2]), cwd=root / "chapters")
        return 0
    if len(argv) >= 2 and not argv[0].startswith("-"):
        for path in write_handouts(Path(argv[0]), [Path(a) for a in argv[1:]]):
            print(f"wrote {path}")
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
