"""The book's tooling (``book/tooling.py``): chapter lint, canonical form, nbval's reference.

The kernel-free parts are tested here; ``make nbval`` and ``make book`` exercise the rest.
"""

from __future__ import annotations

import re

import jupytext
import nbformat
import pytest

from book import tooling
from tests.helpers import CHAPTERS

HEADER = """---
jupytext:
  text_representation:
    extension: .md
    format_name: myst
kernelspec:
  display_name: Python 3
  language: python
  name: python3
---
"""

@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_is_in_jupytext_canonical_form(chapter):
    # What JupyterLab writes when a chapter is opened and saved unchanged.
    text = chapter.read_text()
    again = jupytext.writes(jupytext.read(chapter, fmt="md:myst"), fmt="md:myst")
    assert again == text, (f"{chapter.name} is not in jupytext's canonical form: saving it in "
                           "JupyterLab would rewrite it; run `make canonical`")


def test_canonical_rewrites_only_what_differs(tmp_path):
    chapter = tmp_path / "99-sample.md"
    body = "\n# Title\n\n+++\n\nText.\n\n```{code-cell} ipython3\nx = 1\n```\n"
    chapter.write_text(HEADER + body)
    assert tooling.canonical([chapter], check_only=True) == [chapter]
    assert tooling.canonical([chapter]) == [chapter]
    assert tooling.canonical([chapter], check_only=True) == []


def _lint(tmp_path, capfd, code: str) -> tuple[int, str]:
    chapter = tmp_path / "99-sample.md"
    chapter.write_text(HEADER + f"\n# Title\n\n```{{code-cell}} ipython3\n{code}\n```\n")
    # under build/lint, where pyproject.toml's per-file ignores for chapters apply
    rc = tooling.lint([chapter], outdir=tooling.LINT_DIR / "selftest")
    return rc, capfd.readouterr().out


def test_chapter_lint_finds_unused_imports_and_loop_closures(tmp_path, capfd):
    code = ("import os\nfns = []\nfor k in range(3):\n    fns.append(lambda: k)\n"
            "import math\nprint(math.pi)")
    rc, out = _lint(tmp_path, capfd, code)
    assert rc == 1
    assert "F401" in out and "B023" in out
    assert "E402" not in out  # an import in a later cell is a notebook's normal layout


def test_chapter_lint_accepts_clean_code(tmp_path, capfd):
    rc, out = _lint(tmp_path, capfd, "import math\n\nprint(math.pi)")
    assert rc == 0, out


def test_sanitize_list_is_short_and_matches_only_what_varies():
    patterns = re.findall(r"^regex: (.*)$\n^replace: (.*)$", tooling.SANITIZE.read_text(),
                          flags=re.MULTILINE)
    assert [r for _, r in patterns] == ["0xADDRESS", "UUID"], (
        "book/nbval-sanitize.cfg should hold only object addresses and animation ids; a new "
        "entry hides a difference between two runs, so add it here with its reason")

    def sanitize(text):
        for regex, replace in patterns:
            text = re.sub(regex, replace, text)
        return text

    assert sanitize("<Figure at 0x7f3a2c1d5e90>") == "<Figure at 0xADDRESS>"
    assert sanitize('<img id="_anim_img0123456789abcdef0123456789abcdef">') == \
        '<img id="_anim_imgUUID">'
    for kept in ("0.0489", "zeta = 0.7071067811865476", "1.234e-05", "0x10", "phugoid"):
        assert sanitize(kept) == kept


def test_cells_left_out_of_the_comparison_are_few():
    # one live widget per chapter, at most, and the timing cells
    for chapter in CHAPTERS:
        cells = [c for c in jupytext.read(chapter, fmt="md:myst").cells
                 if tooling.output_not_compared(c)]
        assert len(cells) <= 3, (f"{chapter.name}: {len(cells)} cells whose output nbval does "
                                 "not compare; the determinism test should see nearly all")


def test_volatile_cells_are_few_and_time_something():
    volatile = [(chapter.name, cell.source) for chapter in CHAPTERS
                for cell in jupytext.read(chapter, fmt="md:myst").cells
                if tooling.VOLATILE_TAG in cell.get("metadata", {}).get("tags", [])]
    assert len(volatile) <= 2, f"too many cells escape the determinism test: {volatile}"
    for name, source in volatile:
        assert re.search(r"\btimeit\b|perf_counter|process_time|time\.time", source), (
            f"{name}: a cell tagged {tooling.VOLATILE_TAG} should print timings, nothing else "
            f"that varies:\n{source[:300]}")


def test_reference_notebooks_ignore_only_timings_and_live_widgets(tmp_path):
    executed = tmp_path / "executed"
    (executed / "chapters").mkdir(parents=True)
    new = nbformat.v4.new_code_cell
    nb = nbformat.v4.new_notebook(cells=[
        new("print(1)"),
        new("print(t)", metadata={"tags": [tooling.VOLATILE_TAG]}),
        new("explorer.widget()", metadata={"tags": ["remove-output"]}),
        new("print(2)", metadata={"tags": ["remove-output"]}),
        new("explorer.widget()")])
    nbformat.write(nb, executed / "chapters" / "99-sample.ipynb")
    (out,) = tooling.prepare_reference([tmp_path / "99-sample.md"], executed, tmp_path / "nbval")
    ignored = ["nbval-ignore-output" in c.metadata.get("tags", [])
               for c in nbformat.read(out, as_version=4).cells]
    assert ignored == [False, True, True, False, False]
    with pytest.raises(SystemExit, match="make book"):
        tooling.prepare_reference([tmp_path / "98-missing.md"], executed, tmp_path / "nbval")


def test_preflight_says_how_to_get_chromium(monkeypatch, capsys):
    monkeypatch.setattr(tooling, "chromium", lambda: None)
    assert tooling.preflight() == 1
    assert "apt-get install chromium" in capsys.readouterr().err
