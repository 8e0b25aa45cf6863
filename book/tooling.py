"""The book's build tooling, run from the repository root as ``python -m book.tooling CMD``.

The Makefile calls it; the tests import its paths and its reading of the table of contents.

Commands
--------
convert OUTDIR CHAPTER.md ...
    Convert MyST chapters to ``OUTDIR/<stem>.ipynb`` with jupytext.
run CHAPTER.md ...
    Convert the chapters into a private temporary folder and execute them under nbval without
    comparing outputs (``--nbval-lax``): the quick check while working on one chapter.
compare [CHAPTER.md ...]
    What ``make nbval`` runs after ``make book``: copy the book's executed notebooks
    (``build/_build/jupyter_execute/chapters``) into ``build/nbval``, execute each again under
    nbval in its normal mode and compare every output with the book's, after the substitutions
    of ``book/nbval-sanitize.cfg``. Two kinds of cell are executed but their output is not
    compared: cells tagged ``volatile-output`` (wall-clock timings) and the live widget cells
    (tagged ``remove-output``, calling ``.widget()``), whose figure nbval cannot capture into the
    widget as the book's executor does. This is the determinism test.
execute CHAPTER.md OUT.ipynb
    Execute a chapter in a fresh kernel (nbclient) and write the executed notebook.
execute-all OUTDIR CHAPTER.md ...
    The same for several chapters, one process after another, into ``OUTDIR/<stem>.ipynb``.
lint [CHAPTER.md ...]
    ruff over the chapters' code cells: each chapter is written as a jupytext ``py:percent``
    script into ``build/lint`` and checked with the settings of ``pyproject.toml``
    (whose per-file ignores for ``build/lint`` allow what notebooks do: imports in later cells).
canonical [--check] CHAPTER.md ...
    Rewrite chapters in jupytext's canonical MyST form (what JupyterLab writes on save), so that
    saving a chapter unchanged in Lab changes nothing, with each solution's code cells collapsed
    in Lab (as the book keeps solutions behind toggles); ``--check`` only lists those that
    differ.
cache-guard CACHEDIR [DIR ...]
    Empty the book's execution cache (and the other DIRs, e.g. Sphinx's doctrees) when flightlib
    or environment.txt changed since it was filled: jupyter-cache keys on a notebook's own text
    and Sphinx on its file time, so both would keep outputs computed by an older library. Also
    when the reproduction ledger beside it lacks a chapter, which only an execution records.
mathjax OUTDIR
    Copy the parts of MathJax 3 (es5, CHTML output) that the book needs into OUTDIR.
preflight
    Check what ``make test`` needs besides the venv (Chromium for the browser test) and say
    how to get what is missing.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT / "build"
CHAPTER_DIR = ROOT / "chapters"
TOC_FILE = ROOT / "_toc.yml"
#: Where myst-nb writes each executed page of the book build, as ``<docname>.ipynb``.
EXECUTED = BUILD / "_build" / "jupyter_execute"
NBVAL_DIR = BUILD / "nbval"
LINT_DIR = BUILD / "lint"
SANITIZE = ROOT / "book" / "nbval-sanitize.cfg"
#: Tag of the cells whose output varies from run to run (timings): run, not compared.
VOLATILE_TAG = "volatile-output"
NBVAL_OPTIONS = ["--nbval-current-env", "--nbval-cell-timeout=300", "-p", "no:cacheprovider",
                 "-o", "addopts=", "-o", "filterwarnings=", "-q"]


def chapters() -> list[Path]:
    """The chapters, ``chapters/NN-name.md``, in order."""
    return sorted(CHAPTER_DIR.glob("*.md"))


def read_toc(path: Path = TOC_FILE) -> dict:
    """The table of contents as parsed YAML."""
    import yaml

    return yaml.safe_load(path.read_text())


def toc_files(toc: dict) -> list[str]:
    """Every document the table of contents names (root, chapters, sections), in order."""
    files = [toc["root"]]
    for part in toc.get("parts", []):
        for entry in part.get("chapters", []):
            files.append(entry["file"])
            files.extend(section["file"] for section in entry.get("sections", []))
    return files


def _env_for_kernels() -> dict:
    """The environment of a kernel that must behave like the book build's.

    ``MPLBACKEND`` is dropped (with Agg a figure is not displayed, so its outputs would differ
    from the book's), and so is ``FLIGHTLIB_LEDGER_DIR``: only the book build records checks.
    """
    return {k: v for k, v in os.environ.items()
            if k not in ("MPLBACKEND", "FLIGHTLIB_LEDGER_DIR")}


def convert(outdir: Path, chapter_paths: list[Path]) -> list[Path]:
    """Write ``outdir/<stem>.ipynb`` for each MyST chapter and return the paths."""
    import jupytext

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for chapter in chapter_paths:
        notebook = jupytext.read(chapter, fmt="md:myst")
        if not any(cell.cell_type == "code" for cell in notebook.cells):
            raise SystemExit(f"{chapter}: no code cells; is its jupytext header missing?")
        target = outdir / f"{Path(chapter).stem}.ipynb"
        jupytext.write(notebook, target, fmt="ipynb")
        written.append(target)
    return written


def run(chapter_paths: list[Path]) -> int:
    """Execute chapters under nbval (lax) in a temporary folder; return pytest's exit code."""
    with tempfile.TemporaryDirectory(prefix="nbval-") as tmp:
        paths = convert(Path(tmp), chapter_paths)
        cmd = [sys.executable, "-m", "pytest", "--nbval-lax", *NBVAL_OPTIONS, "--rootdir", tmp,
               *map(str, paths)]
        return subprocess.call(cmd, cwd=tmp, env=_env_for_kernels())


def prepare_reference(chapter_paths: list[Path], executed: Path = EXECUTED,
                      outdir: Path = NBVAL_DIR) -> list[Path]:
    """Copy the book's executed notebooks into ``outdir`` as nbval's reference outputs.

    Cells whose output may not be compared get nbval's ``nbval-ignore-output`` tag: they are
    executed and their errors still fail, but their outputs are not compared (see
    :func:`output_not_compared`).
    """
    import nbformat

    missing = [c.name for c in chapter_paths
               if not (executed / "chapters" / f"{c.stem}.ipynb").exists()]
    if missing:
        raise SystemExit(f"no executed notebook of {', '.join(missing)} in {executed}: "
                         "run `make book` first (make test does)")
    shutil.rmtree(outdir, ignore_errors=True)
    outdir.mkdir(parents=True)
    written = []
    for chapter in chapter_paths:
        nb = nbformat.read(executed / "chapters" / f"{chapter.stem}.ipynb", as_version=4)
        for cell in nb.cells:
            tags = cell.get("metadata", {}).get("tags", [])
            if output_not_compared(cell) and "nbval-ignore-output" not in tags:
                cell.metadata["tags"] = [*tags, "nbval-ignore-output"]
        target = outdir / f"{chapter.stem}.ipynb"
        nbformat.write(nb, target)
        written.append(target)
    return written


def output_not_compared(cell) -> bool:
    """Whether nbval may not compare this code cell's output with the book's.

    True for a cell tagged ``volatile-output`` (it prints wall-clock timings) and for a live
    widget cell (tagged ``remove-output``, so the book does not show it, and calling
    ``.widget()``): the widget draws its figure into an ipywidgets ``Output``, which the book's
    executor (nbclient) records inside the widget but nbval, which does not handle the widget's
    ``clear_output`` messages, records as an extra output of the cell.
    """
    if cell.get("cell_type") != "code":
        return False
    tags = cell.get("metadata", {}).get("tags", [])
    return VOLATILE_TAG in tags or ("remove-output" in tags and ".widget(" in cell.source)


def compare(chapter_paths: list[Path]) -> int:
    """Execute the book's notebooks again under nbval and compare outputs; pytest's exit code."""
    paths = prepare_reference(chapter_paths)
    cmd = [sys.executable, "-m", "pytest", "--nbval", f"--nbval-sanitize-with={SANITIZE}",
           *NBVAL_OPTIONS, "--rootdir", str(NBVAL_DIR), *(p.name for p in paths)]
    return subprocess.call(cmd, cwd=NBVAL_DIR, env=_env_for_kernels())


def execute(chapter: Path, out: Path | None = None):
    """Execute ``chapter`` in a fresh kernel; write the executed notebook to ``out`` if given.

    The kernel talks over IPC (Unix sockets) rather than TCP, so that it cannot meet another
    process's kernel on a TCP port picked at the same moment. Returns the executed notebook.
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
        finally:  # the kernel this function started, whatever happened
            if km.has_kernel:
                km.shutdown_kernel(now=True)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, out)
    return nb


def lint(chapter_paths: list[Path], outdir: Path = LINT_DIR) -> int:
    """ruff over each chapter's code cells (as a jupytext py:percent script); ruff's exit code."""
    import jupytext

    shutil.rmtree(outdir, ignore_errors=True)
    outdir.mkdir(parents=True)
    scripts = []
    for chapter in chapter_paths:
        target = outdir / f"{chapter.stem}.py"
        jupytext.write(jupytext.read(chapter, fmt="md:myst"), target, fmt="py:percent")
        scripts.append(str(target.relative_to(ROOT)))
    ruff = Path(sys.executable).with_name("ruff")
    return subprocess.call([str(ruff if ruff.exists() else "ruff"), "check", *scripts], cwd=ROOT)


#: The cell metadata that collapses a solution's code cell in JupyterLab (input and output
#: hidden until the reader expands them), as the book keeps solutions behind their toggles.
SOLUTION_HIDDEN = {"outputs_hidden": True, "source_hidden": True}


def canonical_text(chapter: Path) -> str:
    """The chapter as jupytext writes it back (what JupyterLab saves), with every solution's
    code cells collapsed in JupyterLab (`SOLUTION_HIDDEN`)."""
    import jupytext

    from classroom.student import solution_code_cells

    notebook = jupytext.read(chapter, fmt="md:myst")
    for cell in solution_code_cells(notebook):
        cell.metadata["jupyter"] = {**cell.metadata.get("jupyter", {}), **SOLUTION_HIDDEN}
    return jupytext.writes(notebook, fmt="md:myst")


def canonical(chapter_paths: list[Path], check_only: bool = False) -> list[Path]:
    """Rewrite (or with ``check_only`` just list) the chapters not in canonical form."""
    differing = []
    for chapter in chapter_paths:
        text = canonical_text(chapter)
        if text != chapter.read_text():
            differing.append(chapter)
            if not check_only:
                chapter.write_text(text)
    return differing


def copy_mathjax(outdir: Path) -> Path:
    """Copy MathJax's ``tex-mml-chtml.js`` and what it loads lazily into ``outdir``."""
    import mathjax  # the django-static-mathjax package: MathJax 3.2.2 as package data

    es5 = Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
    outdir.mkdir(parents=True, exist_ok=True)
    shutil.copy2(es5 / "tex-mml-chtml.js", outdir / "tex-mml-chtml.js")
    for part in ("output/chtml", "input/tex/extensions", "ui", "a11y", "adaptors"):
        if (es5 / part).exists():
            shutil.copytree(es5 / part, outdir / part, dirs_exist_ok=True)
    return outdir / "tex-mml-chtml.js"


@contextmanager
def local_jupyter(app: str = "jupyter_server", *, env: dict | None = None,
                  timeout: float = 60.0):
    """Run a Jupyter server (``app="jupyterlab"`` for JupyterLab) on loopback, serving the
    repository with a fresh token, for as long as the ``with`` block lasts.

    Yields ``(base_url, token, runtime_dir)``; the kernels' connection files are written in
    ``runtime_dir``. ``env`` is added to the server's environment (a value of None removes that
    variable). Raises ``RuntimeError`` with
    the end of the server's log if it does not answer within ``timeout`` seconds; the server is
    terminated (killed after 20 s) on the way out, whatever happened.
    """
    import secrets
    import socket
    import time
    import urllib.error
    import urllib.request

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    token = secrets.token_hex(16)
    with tempfile.TemporaryDirectory(prefix="jupyter-") as tmp:
        runtime = Path(tmp) / "runtime"
        log_path = Path(tmp) / "server.log"
        full_env = {**os.environ, "JUPYTER_RUNTIME_DIR": str(runtime)}
        for name, value in (env or {}).items():
            if value is None:
                full_env.pop(name, None)
            else:
                full_env[name] = value
        with open(log_path, "wb") as log:
            proc = subprocess.Popen(
                [sys.executable, "-m", app, "--no-browser", "--ip=127.0.0.1", f"--port={port}",
                 f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={ROOT}",
                 "--ServerApp.port_retries=0", "--allow-root"],
                stdout=log, stderr=subprocess.STDOUT, env=full_env)
            base = f"http://127.0.0.1:{port}"
            try:
                deadline = time.monotonic() + timeout
                while True:
                    try:
                        urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2)
                        break
                    except (urllib.error.URLError, ConnectionError):
                        if proc.poll() is not None or time.monotonic() > deadline:
                            out = log_path.read_text(errors="replace")[-3000:]
                            raise RuntimeError(f"{app} did not start:\n{out}") from None
                        time.sleep(0.3)
                yield base, token, runtime
            finally:
                proc.terminate()
                try:
                    proc.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()


def library_fingerprint() -> str:
    """SHA-256 over flightlib's sources, the book extension (its code and its static files)
    and environment.txt."""
    import hashlib

    digest = hashlib.sha256()
    files = [*sorted((ROOT / "flightlib").rglob("*.py")),
             *sorted(p for p in (ROOT / "book" / "_ext").rglob("*")
                     if p.is_file() and "__pycache__" not in p.parts)]
    for path in [*files, ROOT / "environment.txt"]:
        digest.update(str(path.relative_to(ROOT)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_guard(cache: Path, *also: Path) -> str:
    """Remove ``cache`` (and ``also``) if filled by another version of the library, or if the
    reproduction ledger (``ledger/`` beside it) lacks a chapter: a chapter served from the
    cache is not executed, so it would record no checks."""
    stamp = cache.parent / f"{cache.name}.fingerprint"
    now = library_fingerprint()
    ledger = cache.parent / "ledger"
    whole = all((ledger / f"{c.stem}.json").is_file() for c in chapters())
    if stamp.exists() and stamp.read_text() == now and whole:
        return "execution cache is current"
    for folder in (cache, *also, ledger):
        shutil.rmtree(folder, ignore_errors=True)
    cache.parent.mkdir(parents=True, exist_ok=True)
    stamp.write_text(now)
    return "library changed: execution cache emptied"


def chromium() -> str | None:
    """The Chromium executable the browser steps drive (:func:`book.browser.chromium`)."""
    from book.browser import chromium as find

    return find()


def preflight() -> int:
    """0 when the machine has what ``make test`` needs besides the venv; else 1 and how-to."""
    if chromium() is None:
        print("make test needs Chromium for the browser test of the built book, and it is not\n"
              "installed. On Debian or Ubuntu: sudo apt-get install chromium\n"
              "(on Ubuntu the package may be chromium-browser). `make book` works without it.",
              file=sys.stderr)
        return 1
    return 0


def _parser():
    import argparse

    parser = argparse.ArgumentParser(prog="python -m book.tooling",
                                     description="The book's build tooling (see the module "
                                                 "docstring for each command).")
    sub = parser.add_subparsers(dest="command", required=True)
    convert_p = sub.add_parser("convert", help="MyST chapters to OUTDIR/<stem>.ipynb")
    convert_p.add_argument("outdir", type=Path)
    convert_p.add_argument("chapters", nargs="+", type=Path)
    for name, help_text in (("run", "execute chapters under nbval, outputs not compared"),
                            ("compare", "execute the book's notebooks again, compare outputs"),
                            ("lint", "ruff over the chapters' code cells")):
        p = sub.add_parser(name, help=help_text)
        p.add_argument("chapters", nargs="+" if name == "run" else "*", type=Path)
    canonical_p = sub.add_parser("canonical", help="rewrite chapters in jupytext's canonical form")
    canonical_p.add_argument("--check", action="store_true", help="only list those that differ")
    canonical_p.add_argument("chapters", nargs="*", type=Path)
    guard = sub.add_parser("cache-guard", help="empty the execution cache when it is stale")
    guard.add_argument("cache", type=Path)
    guard.add_argument("also", nargs="*", type=Path)
    mathjax_p = sub.add_parser("mathjax", help="copy MathJax's CHTML parts into OUTDIR")
    mathjax_p.add_argument("outdir", type=Path)
    execute_p = sub.add_parser("execute", help="execute a chapter into OUT.ipynb")
    execute_p.add_argument("chapter", type=Path)
    execute_p.add_argument("out", type=Path)
    all_p = sub.add_parser("execute-all", help="execute chapters into OUTDIR/<stem>.ipynb")
    all_p.add_argument("outdir", type=Path)
    all_p.add_argument("chapters", nargs="+", type=Path)
    sub.add_parser("preflight", help="is what make test needs besides the venv installed?")
    return parser


def main(argv: list[str]) -> int:
    args = _parser().parse_args(argv)
    chosen = [p.resolve() for p in getattr(args, "chapters", [])] or chapters()
    if args.command == "convert":
        for path in convert(args.outdir.resolve(), chosen):
            print(f"converted {path}")
        return 0
    if args.command == "run":
        return run(chosen)
    if args.command == "compare":
        return compare(chosen)
    if args.command == "lint":
        return lint(chosen)
    if args.command == "canonical":
        differing = canonical(chosen, check_only=args.check)
        for path in differing:
            shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
            print(f"{'not in canonical form' if args.check else 'rewrote'}: {shown}")
        return 1 if args.check and differing else 0
    if args.command == "cache-guard":
        print(cache_guard(args.cache, *args.also))
        return 0
    if args.command == "mathjax":
        print(f"wrote {copy_mathjax(args.outdir)}")
        return 0
    if args.command == "execute-all":
        # one process per chapter, so that no kernel client outlives its chapter
        for chapter in chosen:
            target = args.outdir.resolve() / f"{chapter.stem}.ipynb"
            subprocess.run([sys.executable, "-m", "book.tooling", "execute", str(chapter),
                            str(target)], check=True, timeout=1200, cwd=ROOT)
        return 0
    if args.command == "execute":
        execute(args.chapter.resolve(), args.out)
        print(f"wrote {args.out}")
        return 0
    return preflight()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
