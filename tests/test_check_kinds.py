"""What backs each recorded check, and each number of the prose (``book.provenance``).

Static part (no execution): each ``check(...)`` call in a chapter's code cells names its kind
and what backs it (a source check: a literal expected value written in its quote, the quote in
the source texts, and the reference; a reconstruction: its reference; a cross-check: its
route); "OCR" is written only in a chapter's "Notes on the sources".

After the book build: every number of the prose is printed by the chapter, and the ledger holds
one row per check the build executed, with its kind and what backs it.
"""

from __future__ import annotations

import ast
import json

import nbformat
import pytest

from book import provenance
from book.tooling import EXECUTED
from flightlib.checks import KINDS
from tests.helpers import BUILD, CHAPTERS

SOURCES = provenance.source_texts()
HEADER = ("---\njupytext:\n  text_representation:\n    format_name: myst\nkernelspec:\n"
          "  name: python3\n  display_name: Python 3\n---\n\n")


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_check_says_what_backs_it(chapter):
    assert list(provenance.check_calls(chapter)), f"{chapter.name} records no checks"
    problems = provenance.check_problems(chapter, sources=None)
    assert not problems, "\n".join(map(str, problems))


@pytest.mark.skipif(SOURCES is None, reason="the source texts are not in the repository; set "
                                            "FLIGHTLIB_SOURCES to their folder to look the "
                                            "quotes up")
@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_source_quote_is_in_the_sources(chapter):
    problems = [p for p in provenance.check_problems(chapter, sources=SOURCES)
                if "source texts" in p.what]
    assert not problems, "\n".join(map(str, problems))


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_the_excerpts_story_is_told_in_the_source_notes(chapter):
    problems = provenance.notes_problems(chapter)
    assert not problems, "\n".join(map(str, problems))


def test_the_check_rules_catch_what_they_should(tmp_path):
    """The static rules on a tiny chapter with two good checks and six bad ones."""
    chapter = tmp_path / "99-x.md"
    chapter.write_text(
        HEADER + "```{code-cell} ipython3\n"
        "check('a', x, .0489, kind='source', quote='is very small (.0489) and', "
        "reference='sec. 3.2.1', rtol=1e-3)\n"
        "check('b', x, -0.373 + 0.889j, kind='source', quote='A3 = - 0.373 + j0.889', "
        "reference='eq. (3.10)')\n"
        "check('c', x, y, kind='source', quote='y', reference='eq. (3.12)')\n"
        "check('d', x, 0.693, kind='source', quote='half the amplitude', reference='(3.3,25)')\n"
        "check('e', x, x, kind='cross-check', route='the same')\n"
        "check('f', x, 1.0)\n"
        "check('g', x, 2.0, kind='reconstruction', route='memory')\n"
        "check('h', x, 2.0, kind='cross-check', route='simulation', quote='2.0')\n"
        "```\n")
    sources = ["it is very small (.0489) and A3 = - 0.373 + j0.889"]
    problems = [p.what for p in provenance.check_problems(chapter, sources=sources)]
    assert len(problems) == 8, problems
    assert "printed number" in problems[0]
    assert "0.693 is not written in the quote" in problems[1]
    assert "not found in the source texts" in problems[2]
    assert "itself" in problems[3] and "kind must be" in problems[4]
    assert "gives reference=" in problems[5] and "takes no route=" in problems[6]
    assert "takes no quote=" in problems[7]
    assert "-0.373 + j0.889" not in " ".join(problems[:2])  # the complex literal by its parts


def test_the_prose_rules_catch_what_they_should(tmp_path):
    chapter = tmp_path / "99-y.md"
    chapter.write_text(
        HEADER + "Damping 0.0489, a rise of 20 per cent, 15 to 40 times; see Fig. 2.12, "
        "eqs. (59)-(75) and (2.6,45); $x = 0.25$ and `rtol=1e-3`.\n\n"
        "```{code-cell} ipython3\nprint(0.04893, '20.4 %', 14.6)  # 0.999\n```\n")
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        "print(0.04893, '20.4 %', 14.6)  # 0.999", outputs=[nbformat.v4.new_output(
            "stream", text="0.04893 20.4 % 14.6\n")])])
    found = provenance.prose_numbers(chapter.read_text().split("---\n\n", 1)[1])
    assert found == [("20", "percent"), ("15", "multiple"), ("40", "multiple"),
                     ("0.0489", "decimal")]
    problems = [p.what for p in provenance.prose_problems(chapter, nb)]
    assert len(problems) == 1 and problems[0].startswith("40 (multiple)"), problems
    printed = provenance.printed_numbers(["x = 0.2"], [])
    assert not provenance.backed("20", "percent", printed)  # a percentage is printed as one
    assert not provenance.backed("0.999", "decimal", provenance.printed_numbers(["# 0.999"], []))


def test_the_notes_rule_catches_what_it_should(tmp_path):
    chapter = tmp_path / "99-z.md"
    chapter.write_text(HEADER + "## Theory\n\nThe OCR lost a sign.\n\n"
                       "```{exercise}\n:label: ex\nThe OCR reads x.\n```\n\n"
                       "## Notes on the sources\n\nThe OCR reads 0.033.\n")
    problems = [p.what for p in provenance.notes_problems(chapter)]
    assert len(problems) == 2 and "in an exercise" in problems[1], problems


@pytest.mark.book
@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_number_in_the_prose_is_printed_by_the_chapter(chapter):
    executed = EXECUTED / "chapters" / f"{chapter.stem}.ipynb"
    problems = provenance.prose_problems(chapter, executed)
    assert not problems, "\n".join(map(str, problems))


def _static_calls(chapter) -> tuple[int, int]:
    """(check calls outside any loop or function, those inside one) in the code cells."""
    plain = looped = 0
    for _, cell in provenance.read_cells(chapter):
        if cell.cell_type != "code":
            continue
        tree = ast.parse(provenance._python(cell.source))
        inner = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.For, ast.While, ast.FunctionDef, ast.ListComp,
                                 ast.GeneratorExp, ast.Lambda)):
                inner |= {id(n) for n in ast.walk(node) if isinstance(n, ast.Call)}
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "check":
                looped += id(node) in inner
                plain += id(node) not in inner
    return plain, looped


@pytest.mark.book
def test_the_ledger_holds_every_check_the_build_ran():
    folder = BUILD / "ledger"
    for chapter in CHAPTERS:
        data = json.loads((folder / f"{chapter.stem}.json").read_text())
        rows = data["checks"]
        plain, looped = _static_calls(chapter)
        assert len(rows) == plain if not looped else len(rows) >= plain + looped, (
            f"{chapter.stem}: {len(rows)} ledger rows for {plain} check calls "
            f"(+{looped} in loops)")
        assert all(r["kind"] in KINDS and r["reference"] for r in rows)
        assert all(bool(r.get("quote")) == (r["kind"] == "source") for r in rows), chapter.stem
