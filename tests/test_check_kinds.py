"""Every recorded check says what kind of check it is, and a source check shows the source's
number as the source prints it.

Static part (no execution): each ``check(...)`` call in a chapter's code cells names its
``kind``; a ``"source"`` check gives ``ref`` (the equation, table or figure) and an ``expected``
that is a literal number (or a list/tuple of them), so a reader can find it in the source; a
``"cross-check"`` gives ``route``; and no check compares an expression with itself.

Ledger part (after the book build): every check the chapters ran was recorded with a kind and
a reference, which the reproduction ledger shows and counts per chapter and kind.
"""

from __future__ import annotations

import ast
import json
import numbers
from pathlib import Path

import jupytext
import pytest

from flightlib.checks import KINDS
from tests.conftest import CHAPTERS, ROOT


def _check_calls(chapter: Path):
    """(cell number, call node, source line) for every ``check(...)`` in the code cells."""
    nb = jupytext.read(chapter, fmt="md:myst")
    for k, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        source = "\n".join(line for line in cell.source.splitlines()
                           if not line.lstrip().startswith(("%", "!")))
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) \
                    and node.func.id == "check":
                yield k, node, ast.get_source_segment(source, node).splitlines()[0]


def _is_number_literal(node) -> bool:
    try:
        value = ast.literal_eval(node)
    except ValueError:
        return False

    def numeric(v):
        if isinstance(v, (list, tuple)):
            return len(v) > 0 and all(numeric(x) for x in v)
        return isinstance(v, numbers.Number) and not isinstance(v, bool)

    return numeric(value)


def _text(node) -> bool:
    """A non-empty string constant, or an f-string."""
    return (isinstance(node, ast.Constant) and isinstance(node.value, str)
            and node.value.strip() != "") or isinstance(node, ast.JoinedStr)


def _problems(chapter: Path) -> list[str]:
    found = []
    for k, call, line in _check_calls(chapter):
        where = f"{chapter.name} cell {k}: {line}"
        kw = {w.arg: w.value for w in call.keywords}
        if None in kw:
            found.append(f"{where}: pass kind/ref/route/expected by name, not through **")
            continue
        args = list(call.args)
        computed = args[1] if len(args) > 1 else kw.get("computed")
        expected = args[2] if len(args) > 2 else kw.get("expected")
        kind = kw.get("kind")
        if not (isinstance(kind, ast.Constant) and kind.value in KINDS):
            found.append(f"{where}: kind must be one of {KINDS}, written as a literal")
            continue
        if computed is not None and expected is not None \
                and ast.dump(computed) == ast.dump(expected):
            found.append(f"{where}: compares an expression with itself")
        if kind.value == "source":
            if "ref" not in kw or not _text(kw["ref"]):
                found.append(f"{where}: a source check names its equation/table/figure in ref")
            if expected is None or not _is_number_literal(expected):
                found.append(f"{where}: a source check's expected value is the printed number, "
                             "typed as a literal")
        elif "route" not in kw or not _text(kw["route"]):
            found.append(f"{where}: a cross-check names its independent route in route")
    return found


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_check_declares_its_kind(chapter):
    calls = list(_check_calls(chapter))
    assert calls, f"{chapter.name} records no checks"
    problems = _problems(chapter)
    assert not problems, "\n".join(problems)


def test_the_rules_catch_what_they_should(tmp_path):
    """The static rules on a tiny chapter with one good and four bad checks."""
    chapter = tmp_path / "99-x.md"
    chapter.write_text(
        "---\njupytext:\n  text_representation:\n    format_name: myst\nkernelspec:\n"
        "  name: python3\n  display_name: Python 3\n---\n\n"
        "```{code-cell} ipython3\n"
        "check('a', x, 0.0489, kind='source', ref='eq. (3.12)', rtol=1e-3)\n"
        "check('b', x, y, kind='source', ref='eq. (3.12)')\n"
        "check('c', x, x, kind='cross-check', route='the same')\n"
        "check('d', x, 1.0)\n"
        "check('e', x, 2.0, kind='cross-check')\n"
        "```\n")
    problems = _problems(chapter)
    assert len(problems) == 4, problems
    assert "printed number" in problems[0] and "itself" in problems[1]
    assert "kind must be" in problems[2] and "route" in problems[3]


def _ledger_rows() -> dict[str, list[dict]]:
    from flightlib.checks import ledger_dir

    folder = ledger_dir()
    return {p.stem: json.loads(p.read_text()) for p in sorted(folder.glob("*.json"))
            if (ROOT / "chapters" / f"{p.stem}.md").exists()}


@pytest.mark.book
def test_ledger_rows_carry_kind_and_reference():
    rows = _ledger_rows()
    assert set(rows) == {c.stem for c in CHAPTERS}, "the book build writes a ledger per chapter"
    for chapter, entries in rows.items():
        assert entries, f"{chapter}: no checks recorded"
        unclassified = [r["label"] for r in entries if r.get("kind") not in KINDS]
        assert not unclassified, f"{chapter}: checks without a kind: {unclassified[:5]}"
        missing = [r["label"] for r in entries if not r.get("reference")]
        assert not missing, f"{chapter}: checks without a reference or route: {missing[:5]}"
