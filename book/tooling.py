"""Notebook plumbing for the Makefile and the tests (run as ``python -m tests.notebooks``).

Subcommands
-----------
convert OUTDIR CHAPTER.md ...
    Convert MyST chapters to ``.ipynb`` in OUTDIR with jupytext (what ``make nbval`` runs).
run CHAPTER.md ...
    Convert the chapters into a private temporary folder and execute them with nbval, exactly
    as ``make nbval`` does; for working on one chapter without touching ``build/``.
execute CHAPTER.md OUT.ipynb
    Execute a chapter in a fresh kernel (nbclient) and write the executed notebook.
execute-all OUTDIR CHAPTER.md ...
    The same for several chapters, one after another, into OUTDIR/<stem>.ipynb.
lab-settings VENV
    Make JupyterLab open ``.md`` files as notebooks (jupytext) by default in this venv.
cache-guard CACHEDIR [DIR ...]
    Empty the book's execution cache (and the other DIRs, e.g. Sphinx's doctrees) when flightlib
    or environment.txt changed since it was filled: jupyter-cache keys on a notebook's own text
    and Sphinx on its file time, so both would keep outputs computed by an older library.
mathjax OUTDIR
    Copy the parts of MathJax 3 (es5, CHTML output) that the book needs into OUTDIR.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def convert(outdir: Path, chapters: list[Path]) -> list[Path]:
    """Write ``outdir/<stem>.ipynb`` for each MyST chapter and return the paths."""
    import jupytext

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for chapter in chapters:
        notebook = jupytext.read(chapter, fmt="md:myst")
        if not any(cell.cell_type == "code" for cell in notebook.cells):
            raise SystemExit(f"{chapter}: no code cells; is its jupytext header missing?")
        target = outdir / f"{Path(chapter).stem}.ipynb"
        jupytext.write(notebook, target, fmt="ipynb")
        written.append(target)
    return written


def run(chapters: list[Path]) -> int:
    """Execute chapters under nbval in a temporary folder; return pytest's exit code."""
    with tempfile.TemporaryDirectory(prefix="nbval-") as tmp:
        paths = convert(Path(tmp), chapters)
        cmd = [sys.executable, "-m", "pytest", "--nbval-lax", "--nbval-current-env",
               "--nbval-cell-timeout=300", "-p", "no:cacheprovider", "-o", "addopts=",
               "-o", "filterwarnings=", "--rootdir", tmp, *map(str, paths)]
        return subprocess.call(cmd, cwd=tmp)


def execute(chapter: Path, out: Path) -> Path:
    """Execute ``chapter`` in a fresh kernel and write the notebook with its outputs to ``out``.

    The kernel talks over IPC (Unix sockets) rather than TCP, so that it cannot meet another
    process's kernel on a TCP port picked at the same moment.
    """
    import jupytext
    import nbclient
    import nbformat
    from jupyter_client.manager import KernelManager

    nb = jupytext.read(chapter, fmt="md:myst")
    with tempfile.TemporaryDirectory(prefix="kernel-ipc-") as sockets:
        km = KernelManager(kernel_name="python3", transport="ipc",
                           ip=str(Path(sockets) / "kernel"))
        try:
            nbclient.NotebookClient(nb, km=km, timeout=600, kernel_name="python3",
                                    resources={"metadata": {"path": str(chapter.parent)}}
                                    ).execute()
        finally:  # a kernel manager passed in is the caller's to shut down
            if km.has_kernel:
                km.shutdown_kernel(now=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, out)
    return out


def lab_settings(venv: Path) -> Path:
    """Set the default viewer of Markdown files to the jupytext notebook in ``venv``."""
    settings = venv / "share" / "jupyter" / "lab" / "settings"
    settings.mkdir(parents=True, exist_ok=True)
    path = settings / "overrides.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    data.setdefault("@jupyterlab/docmanager-extension:plugin", {}).setdefault(
        "defaultViewers", {}).update({"markdown": "Jupytext Notebook", "myst": "Jupytext Notebook"})
    path.write_text(json.dumps(data, indent=2))
    return path


def copy_mathjax(outdir: Path) -> Path:
    """Copy MathJax's ``tex-mml-chtml.js`` and what it loads lazily into ``outdir``."""
    import shutil

    import mathjax  # the django-static-mathjax package: MathJax 3.2.2 as package data

    es5 = Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
    outdir.mkdir(parents=True, exist_ok=True)
    shutil.copy2(es5 / "tex-mml-chtml.js", outdir / "tex-mml-chtml.js")
    for part in ("output/chtml", "input/tex/extensions", "ui", "a11y", "adaptors"):
        if (es5 / part).exists():
            shutil.copytree(es5 / part, outdir / part, dirs_exist_ok=True)
    return outdir / "tex-mml-chtml.js"


def library_fingerprint() -> str:
    """SHA-256 over flightlib's sources, the book extension and environment.txt."""
    import hashlib

    digest = hashlib.sha256()
    files = [*sorted((ROOT / "flightlib").rglob("*.py")),
             *sorted((ROOT / "book" / "_ext").rglob("*.py"))]
    for path in [*files, ROOT / "environment.txt"]:
        digest.update(str(path.relative_to(ROOT)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_guard(cache: Path, *also: Path) -> str:
    """Remove ``cache`` (and ``also``) if filled by another version of the library."""
    import shutil

    stamp = cache.parent / f"{cache.name}.fingerprint"
    now = library_fingerprint()
    if stamp.exists() and stamp.read_text() == now:
        return "execution cache is current"
    for folder in (cache, *also):
        shutil.rmtree(folder, ignore_errors=True)
    cache.parent.mkdir(parents=True, exist_ok=True)
    stamp.write_text(now)
    return "library changed: execution cache emptied"


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    command, args = argv[0], argv[1:]
    if command == "convert" and len(args) >= 2:
        for path in convert(Path(args[0]), [Path(a) for a in args[1:]]):
            print(f"converted {path}")
        return 0
    if command == "run" and args:
        return run([Path(a).resolve() for a in args])
    if command == "cache-guard" and args:
        print(cache_guard(*map(Path, args)))
        return 0
    if command == "mathjax" and len(args) == 1:
        print(f"wrote {copy_mathjax(Path(args[0]))}")
        return 0
    if command == "execute-all" and len(args) >= 2:
        # one process per chapter, so that no kernel client outlives its chapter
        for chapter in args[1:]:
            target = Path(args[0]) / f"{Path(chapter).stem}.ipynb"
            subprocess.run([sys.executable, "-m", "tests.notebooks", "execute", chapter,
                            str(target)], check=True, timeout=1200)
        return 0
    if command == "execute" and len(args) == 2:
        print(f"wrote {execute(Path(args[0]).resolve(), Path(args[1]))}")
        return 0
    if command == "lab-settings" and len(args) == 1:
        print(f"wrote {lab_settings(Path(args[0]))}")
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
