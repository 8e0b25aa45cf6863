"""Sphinx extension: the reproduction ledger, made at build time from the chapters' check cells.

Loading the extension sets ``FLIGHTLIB_LEDGER_DIR`` to the build folder's ``ledger/`` (beside
``_build``), so the kernels that execute the chapters record their checks there
(``flightlib.checks`` records only when asked). The ``{reproduction-ledger}`` directive turns
those records into one table per chapter, of four columns so that it fits the book's column:
what is compared, with the kind of check and what backs it (for a source check the source's
words that print the number and where; for a reconstruction the reference of the restored
value; for a cross-check the independent route); the expected and the computed value; and the
difference and the tolerance (a failed check says so there; the count of passed checks heads
each table). The page is read after all other documents (which the notebook executor runs as it
reads them) and on every build. It is made from one complete execution: a chapter of the table
of contents whose ledger is missing, or was recorded from other code than the chapter's current
code cells, fails the build with a message that names it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.errors import ExtensionError
from sphinx.util.docutils import SphinxDirective

LEDGER_DOC = "book/ledger"
#: What the ledger calls each kind of check in its summary.
KIND_WORDS = {"source": "reproduced from a number the source prints",
              "reconstruction": "compared with a value restored where the source lost it",
              "cross-check": "cross-checked by an independent route"}


def _cell(text: str) -> str:
    """Text safe inside a Markdown table cell: no column break, no line break."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _short(value, limit: int = 48) -> str:
    if isinstance(value, dict) and "size" in value:
        what = "magnitudes" if value.get("complex") else "values"
        return f"{value['size']} {what} in [{value['min']:.4g}, {value['max']:.4g}]"
    if isinstance(value, list):
        flat = json.dumps(value)
        if len(value) == 2 and all(isinstance(v, float) for v in value):
            flat = f"{value[0]:.6g} {'+' if value[1] >= 0 else '-'} {abs(value[1]):.6g}j"
    elif isinstance(value, float):
        flat = f"{value:.6g}"
    else:
        flat = str(value)
    flat = flat if len(flat) <= limit else flat[: limit - 3] + "..."
    return _cell(flat)


def _backing(row: dict) -> str:
    if row["kind"] == "source":
        return f"{_cell(row['reference'])}: “{_cell(row.get('quote') or '')}”"
    return _cell(row["reference"])


def chapter_ledgers(folder: Path, chapters: list[str], root: Path) -> dict[str, list[dict]]:
    """Each chapter's recorded checks; raises when one is missing or stale (names which)."""
    from flightlib.checks import code_fingerprint

    ledgers = {}
    for doc in chapters:
        stem = Path(doc).name
        path = folder / f"{stem}.json"
        if not path.is_file():
            raise ExtensionError(
                f"the reproduction ledger has no record of {doc}: it was not executed in this "
                f"build (its outputs came from the execution cache). Empty the cache "
                f"(make clean) and build again.")
        data = json.loads(path.read_text())
        current = code_fingerprint(root / f"{doc}.md")
        if data.get("fingerprint") != current:
            raise ExtensionError(
                f"the reproduction ledger of {doc} ({path}) was recorded from other code than "
                f"the chapter's current code cells. Empty the cache (make clean) and build "
                f"again.")
        ledgers[doc] = data["checks"]
    return ledgers


class ReproductionLedger(SphinxDirective):
    """Insert the ledger tables (no arguments)."""

    has_content = False

    def run(self):
        from flightlib.checks import KINDS

        chapters = sorted(d for d in self.env.found_docs if d.startswith("chapters/"))
        ledgers = chapter_ledgers(Path(os.environ["FLIGHTLIB_LEDGER_DIR"]), chapters,
                                  Path(self.env.srcdir))
        lines: list[str] = []
        counts = {kind: 0 for kind in KINDS}
        total = passed = 0
        for doc, rows in ledgers.items():
            total += len(rows)
            passed += sum(r["passed"] for r in rows)
            kinds = {kind: sum(r["kind"] == kind for r in rows) for kind in KINDS}
            for kind, n in kinds.items():
                counts[kind] += n
            by_kind = ", ".join(f"{n} {kind}" for kind, n in kinds.items() if n)
            lines += ["", f"## {{doc}}`/{doc}`", "",
                      f"{len(rows)} checks ({by_kind}), {sum(r['passed'] for r in rows)} "
                      "passed.", "",
                      "| # | what is compared; its kind and what backs it | expected; computed | "
                      "difference; tolerance |",
                      "|---|---|---|---|"]
            for k, r in enumerate(rows, start=1):
                tol = f"rtol {r['rtol']:.3g}" + (f", atol {r['atol']:.3g}" if r["atol"] else "")
                dev = r.get("deviation")
                dev = "-" if dev is None else f"{dev:.2g}"
                verdict = "" if r["passed"] else " **FAILED**"
                lines.append(f"| {k} | **{_cell(r['label'])}**; *{r['kind']}*: {_backing(r)} | "
                             f"{_short(r['expected'])}; {_short(r['computed'])} | "
                             f"{dev}; {tol}{verdict} |")
        parts = "; ".join(f"{counts[kind]} {KIND_WORDS[kind]}" for kind in KINDS)
        summary = nodes.paragraph(text=f"{total} checks recorded across {len(ledgers)} "
                                       f"chapters: {parts}. {passed} passed, "
                                       f"{total - passed} failed.")
        container = nodes.container(classes=["reproduction-ledger"])
        self.state.nested_parse(StringList(lines, source="reproduction-ledger"),
                                self.content_offset, container)
        return [summary, container]


def _read_ledger_last(app, env, docnames):
    if LEDGER_DOC in docnames:
        docnames.remove(LEDGER_DOC)
        docnames.append(LEDGER_DOC)


def _always_outdated(app, env, added, changed, removed):
    return [LEDGER_DOC] if LEDGER_DOC in env.found_docs else []


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    """Drop repeated script tags: sphinx-thebe registers its inline configuration once per
    read phase, and a second copy redeclares ``const THEBE_JS_URL`` (a JavaScript error)."""
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        attributes = getattr(script, "attributes", {})
        key = (getattr(script, "filename", str(script)) or "", attributes.get("body"))
        if key not in seen:
            seen.add(key)
            unique.append(script)
    scripts[:] = unique


def _ledger_folder(app) -> Path:
    """``ledger/`` in the build folder: ``--path-output`` holds ``_build/<builder>``."""
    return Path(app.outdir).resolve().parents[1] / "ledger"


def setup(app):
    # the kernels that execute the chapters inherit this process's environment
    os.environ["FLIGHTLIB_LEDGER_DIR"] = str(_ledger_folder(app))
    app.add_directive("reproduction-ledger", ReproductionLedger)
    app.connect("html-page-context", _dedupe_scripts)
    app.connect("env-before-read-docs", _read_ledger_last)
    app.connect("env-get-outdated", _always_outdated)
    return {"version": "1.0", "parallel_read_safe": False, "parallel_write_safe": True}


__all__ = ["setup", "ReproductionLedger", "chapter_ledgers"]
