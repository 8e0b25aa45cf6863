"""Sphinx extension: the reproduction ledger, made at build time from the chapters' check cells.

Every ``check(...)`` a chapter runs is recorded by ``flightlib.checks`` in
``build/ledger/<chapter>.json``. The ``{reproduction-ledger}`` directive turns those records
into one table per chapter: what is compared, the kind of check ("source": a number the source
prints, with the equation, table or figure; "cross-check": two independent routes, with the
route named), the expected and the computed value and whether the check passed, and a count of
the checks per chapter and kind. So that it sees every chapter's checks, the page holding it is
read after all other documents (which the notebook executor runs as it reads them) and is re-read
on every build.
"""

from __future__ import annotations

import json
from pathlib import Path

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective

LEDGER_DOC = "book/ledger"


def _short(value, limit: int = 60) -> str:
    if isinstance(value, dict) and "size" in value:
        what = "|values|" if value.get("complex") else "values"
        return f"{value['size']} {what} in [{value['min']:.4g}, {value['max']:.4g}]"
    if isinstance(value, list):
        flat = json.dumps(value)
        if len(value) == 2 and all(isinstance(v, float) for v in value):
            flat = f"{value[0]:.6g} {'+' if value[1] >= 0 else '-'} {abs(value[1]):.6g}j"
    elif isinstance(value, float):
        flat = f"{value:.6g}"
    else:
        flat = str(value)
    flat = flat.replace("|", "\\|")
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


class ReproductionLedger(SphinxDirective):
    """Insert the ledger tables (no arguments)."""

    has_content = False

    def run(self):
        from flightlib.checks import KINDS, ledger_dir

        folder = ledger_dir()
        chapters = sorted(folder.glob("*.json")) if folder.is_dir() else []
        known = set(self.env.found_docs)
        lines: list[str] = []
        total = passed = 0
        counts: dict[str, dict[str, int]] = {}
        for path in chapters:
            doc = f"chapters/{path.stem}"
            if doc not in known:
                continue
            rows = json.loads(path.read_text())
            total += len(rows)
            passed += sum(r["passed"] for r in rows)
            kinds = {kind: sum(r["kind"] == kind for r in rows) for kind in KINDS}
            counts[doc] = kinds
            by_kind = ", ".join(f"{n} {kind}" for kind, n in kinds.items() if n)
            lines += ["", f"## {{doc}}`/{doc}`", "",
                      f"{len(rows)} checks ({by_kind}), {sum(r['passed'] for r in rows)} "
                      "passed.", "",
                      "| # | compared | kind | source reference or independent route | "
                      "expected | computed | max difference | tolerance | result |",
                      "|---|---|---|---|---|---|---|---|---|"]
            for k, r in enumerate(rows, start=1):
                tol = f"rtol {r['rtol']:g}" + (f", atol {r['atol']:g}" if r["atol"] else "")
                label = r["label"].replace("|", "\\|")
                dev = r.get("deviation")
                dev = "-" if dev is None else f"{dev:.2g}"
                reference = r.get("reference", "").replace("|", "\\|") or "-"
                lines.append(f"| {k} | {label} | {r['kind']} | {reference} | "
                             f"{_short(r['expected'])} | "
                             f"{_short(r['computed'])} | {dev} | {tol} | "
                             f"{'passed' if r['passed'] else '**FAILED**'} |")
        n_source = sum(c["source"] for c in counts.values())
        n_cross = sum(c["cross-check"] for c in counts.values())
        summary = nodes.paragraph(text=f"{total} checks recorded across {len(counts)} "
                                       f"chapter(s): {n_source} against a number the source "
                                       f"prints, {n_cross} cross-checks between independent "
                                       f"routes; {passed} passed, {total - passed} failed.")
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


def setup(app):
    app.add_directive("reproduction-ledger", ReproductionLedger)
    app.connect("html-page-context", _dedupe_scripts)
    app.connect("env-before-read-docs", _read_ledger_last)
    app.connect("env-get-outdated", _always_outdated)
    return {"version": "1.0", "parallel_read_safe": False, "parallel_write_safe": True}


__all__ = ["setup", "ReproductionLedger", "Path"]
