"""The book's shape: every chapter is in the table of contents and opens as a notebook."""

import jupytext
import pytest

from tests.helpers import CHAPTERS, ROOT, TOC_FILES


def test_there_are_chapters():
    assert CHAPTERS, "chapters/ holds no .md chapter"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_chapter_is_in_the_toc(chapter):
    assert f"chapters/{chapter.stem}" in TOC_FILES, (
        f"{chapter.relative_to(ROOT)} is missing from _toc.yml, so the book would leave it out")


def test_every_toc_entry_exists():
    missing = [f for f in TOC_FILES if not (ROOT / f"{f}.md").exists()]
    assert not missing, f"_toc.yml names files that do not exist: {missing}"


def test_chapters_are_numbered_and_in_order():
    listed = [f.split("/")[-1] for f in TOC_FILES if f.startswith("chapters/")]
    assert listed == sorted(listed), f"chapters out of numeric order in _toc.yml: {listed}"
    for stem in listed:
        assert stem[:2].isdigit() and stem[2] == "-", f"chapter {stem} is not named NN-title"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_is_a_myst_notebook_with_code(chapter):
    text = chapter.read_text()
    assert text.startswith("---\njupytext:"), f"{chapter.name} lacks the jupytext header"
    nb = jupytext.reads(text, fmt="md:myst")
    assert nb.metadata["kernelspec"]["name"] == "python3"
    assert sum(c.cell_type == "code" for c in nb.cells) >= 3
    assert nb.metadata["jupytext"]["text_representation"]["format_name"] == "myst"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_records_checks_and_has_exercises(chapter):
    text = chapter.read_text()
    assert f'for_chapter("{chapter.stem}")' in text, (
        f"{chapter.name} should make its checker with for_chapter({chapter.stem!r})")
    assert text.count("```{exercise}") >= 3, f"{chapter.name} has fewer than three exercises"
    assert text.count("{solution-start}") >= text.count("```{exercise}"), (
        f"{chapter.name}: every exercise needs a gated {{solution-start}} ... {{solution-end}}")
    assert text.count("{solution-start}") == text.count("{solution-end}")


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_no_code_cell_nested_in_a_directive(chapter):
    # myst-nb only turns top-level code-cell directives into cells; a nested one is a warning,
    # which the -W book build turns into an error.
    import re

    nested = re.search(r"````+\{(?!code-cell)[a-z-]+\}[^`]*?```\{code-cell\}", chapter.read_text())
    assert nested is None, (
        f"{chapter.name}: code-cell nested inside a directive; use the gated syntax")


def test_no_notebooks_are_tracked():
    import subprocess

    tracked = subprocess.run(["git", "ls-files", "*.ipynb"], cwd=ROOT, capture_output=True,
                             text=True, check=False).stdout.split()
    assert not tracked, f"notebooks are kept as MyST text only; git tracks {tracked}"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_figure_is_captioned_named_and_referred_to(chapter):
    """Each cell that draws a figure gives it a numbered caption (myst-nb's ``figure``
    metadata with a caption and a ``fig-NN-...`` name) and the text refers to it by number."""
    notebook = jupytext.read(chapter, fmt="md:myst")
    text = "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "markdown")
    unnamed, unreferred = [], []
    for k, cell in enumerate(notebook.cells):
        if cell.cell_type != "code" or "figure-code" not in cell.metadata.get("tags", []):
            continue
        figure = cell.metadata.get("mystnb", {}).get("figure", {})
        name = figure.get("name", "")
        if not (figure.get("caption") and name.startswith(f"fig-{chapter.stem[:2]}-")):
            unnamed.append(k)
        elif f"{{numref}}`{name}`" not in text:
            unreferred.append(name)
    assert not unnamed, f"{chapter.name}: figure cells without a caption and a name: {unnamed}"
    assert not unreferred, f"{chapter.name}: figures the text never refers to: {unreferred}"
