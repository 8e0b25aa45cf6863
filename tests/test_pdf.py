"""The book as one PDF (``make pdf``): checked with poppler's pdftotext and pdfimages.

* every chapter title (with its number) and every section heading of the chapters and of the
  front and back matter (their ``#`` and ``##`` Markdown headings) is in the text, outside the
  contents list;
* no raw TeX outside code: no ``$$``, ``\\frac``, ``\\begin`` or any other backslash command
  nor a ``$...$`` pair, except in lines that are code of the chapters (their code cells and
  inline code, which print as written);
* the figures are embedded: at least as many images as the single-page build shows;
* the bibliography is there; the page count is printed.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import unicodedata
from pathlib import Path

import pytest

from tests.helpers import BUILD, ROOT, TOC_FILES

PDF = BUILD / "book.pdf"
SINGLE_PAGE = BUILD / "_build" / "singlehtml" / "flightlib-book.html"
pytestmark = pytest.mark.pdf

RAW_TEX = re.compile(r"\$\$|\\[A-Za-z]{2,}|\$[^$\s][^$]*\$")


def _documents() -> list[Path]:
    return [ROOT / f"{d}.md" for d in TOC_FILES]


def _markdown(path: Path) -> tuple[list[tuple[int, str]], list[str]]:
    """(level, text) of the # and ## headings outside code fences; the code of the file."""
    headings, code = [], []
    fence = None
    for line in path.read_text(encoding="utf-8").splitlines():
        stripped = line.strip()
        opener = re.match(r"^(`{3,}|~{3,})", stripped)
        if fence is None and opener:
            fence = opener.group(1)
            continue
        if fence is not None:
            if stripped == fence:
                fence = None
            else:
                code.append(line)
            continue
        match = re.match(r"^(#{1,2})\s+(.+?)\s*$", line)
        if match:
            headings.append((len(match.group(1)), match.group(2)))
        code += re.findall(r"`([^`]+)`", line)
    return headings, code


def _norm(text: str) -> str:
    text = unicodedata.normalize("NFKC", text)
    for old, new in {"’": "'", "‘": "'", "“": '"', "”": '"', "–": "-", "—": "-",
                     "−": "-", "\u00ad": ""}.items():
        text = text.replace(old, new)
    return " ".join(text.split())


def _fragments(heading: str) -> list[str]:
    """The plain-text pieces of a Markdown heading (math, roles and markup removed)."""
    heading = re.sub(r"\{[a-z:]+\}`[^`]*`", " ", heading)          # {cite}`x` roles
    heading = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)      # links
    heading = heading.replace("---", "-").replace("--", "-")
    pieces = re.split(r"\$[^$]*\$|`[^`]*`", heading)               # math and code
    return [p for p in (_norm(re.sub(r"[*_]", "", x)).strip(" .,:;") for x in pieces)
            if len(p) >= 3]


@pytest.fixture(scope="module")
def pages() -> list[str]:
    if not PDF.exists():
        pytest.fail(f"no {PDF}: run `make pdf`")
    if not shutil.which("pdftotext"):
        pytest.fail("pdftotext is missing: install poppler-utils (.ci/run does)")
    text = subprocess.run(["pdftotext", "-enc", "UTF-8", str(PDF), "-"], check=True,
                          capture_output=True, text=True).stdout
    return text.split("\f")


@pytest.fixture(scope="module")
def body(pages) -> str:
    """The text of the PDF without its contents list (which repeats every heading)."""
    first_title = _fragments(_markdown(_documents()[1])[0][0][1])[0]
    start = next(i for i, p in enumerate(pages) if _norm(p).startswith("Contents"))
    end = next(i for i in range(start + 1, len(pages))
               if _norm(pages[i]).startswith(first_title))
    return _norm(" ".join(pages[:start] + pages[end:]))


def test_page_count_is_printed(pages):
    info = subprocess.run(["pdfinfo", str(PDF)], check=True, capture_output=True,
                          text=True).stdout
    count = int(re.search(r"^Pages:\s+(\d+)", info, re.MULTILINE).group(1))
    print(f"\nPDF {PDF}: {count} pages")
    assert count == len([p for p in pages if p.strip()]) or count >= len(_documents())


def test_contents_lists_every_document(pages):
    start = next(i for i, p in enumerate(pages) if _norm(p).startswith("Contents"))
    contents = _norm(" ".join(pages[start:start + 4]))
    for doc in _documents()[1:]:
        title = _fragments(_markdown(doc)[0][0][1])[0]
        assert title in contents, f"the contents list has no entry for {doc.name}: {title}"


def test_every_heading_is_in_the_text(body):
    missing = []
    for doc in _documents():
        for _, heading in _markdown(doc)[0]:
            # hyphens left out of the comparison: pdftotext dropped the one of "Figs. 8-14"
            # in a bold heading (and read "---" in code as "--")
            missing += [f"{doc.name}: {f}" for f in _fragments(heading)
                        if f.replace("-", "") not in body.replace("-", "")]
    assert not missing, f"{len(missing)} heading(s) missing from the PDF: {missing[:8]}"


def test_chapters_are_numbered(body):
    chapters = [d for d in _documents() if d.parent.name == "chapters"]
    for number, doc in enumerate(chapters, start=1):
        title = _fragments(_markdown(doc)[0][0][1])[0]
        assert f"{number}. {title}" in body, f"chapter {number} '{title}' is not numbered"


def test_no_raw_tex_outside_code(pages):
    code = []
    for doc in _documents():
        code += _markdown(doc)[1]
    # runs of hyphens compared as one: pdftotext gave "|--|" for a code line's "|---|"
    corpus = re.sub(r"-+", "-", _norm(" ".join(code)))
    raw = []
    for page_number, page in enumerate(pages, start=1):
        for line in page.splitlines():
            found = RAW_TEX.search(line)
            if found and re.sub(r"-+", "-", _norm(line)) not in corpus:
                raw.append(f"p. {page_number}: {line.strip()[:90]}")
    assert not raw, f"{len(raw)} line(s) with raw TeX in the PDF: {raw[:6]}"


def test_figures_are_embedded():
    if not SINGLE_PAGE.exists():
        pytest.fail(f"no {SINGLE_PAGE}: run `make pdf`")
    html = SINGLE_PAGE.read_text(encoding="utf-8")
    figures = len(re.findall(r'<img [^>]*src="(?:_images/|data:image)', html)) + \
        len(re.findall(r'<img id="_anim_img', html))   # a sweep shows one frame
    listing = subprocess.run(["pdfimages", "-list", str(PDF)], check=True,
                             capture_output=True, text=True).stdout.splitlines()[2:]
    images = [row for row in listing if row.split()[2] == "image"]
    print(f"\n{len(images)} images embedded for {figures} figures")
    assert figures > 0 and len(images) >= figures


def test_bibliography_is_printed(body):
    assert "Bibliography" in body
    assert "Etkin" in body and "Dynamics of Atmospheric Flight" in body
