"""The book's two PDFs (``make pdf``): checked with poppler (pdftotext, pdftohtml, pdfimages,
pdfinfo, pdftoppm), each test for the student's and the lecturer's edition.

* the title page names the title, the four sources, the version, the date and the licences;
* the contents list gives a page number for every entry, and each entry's heading is on it;
* type sizes: the median height (``pdftotext -bbox``) of the prose's words is at least 10 pt
  and of the code's at least 8.5 pt. Prose and code are told apart by font: the print style
  sheet sets prose in DejaVu Serif and code in DejaVu Sans Mono (headings, captions and the
  page numbers in DejaVu Sans, the equations in MathJax's fonts); ``pdftohtml -xml`` gives
  each run of text with its font, and a word of ``pdftotext -bbox`` takes the font of the run
  its centre lies in;
* the student's edition holds no solution text (taken from the single-page build's
  sphinx-exercise solutions); the lecturer's holds every solution, in the appendix after its
  chapter, headed with its exercise's number and title, and each exercise names the page of
  its solution;
* no page is more than half empty, except the last page of a document (and the title page and
  the contents);
* every chapter title (with its number) and every section heading of the chapters and of the
  front and back matter (their ``#`` and ``##`` Markdown headings) is in the text, outside the
  contents list;
* no raw TeX outside code: no ``$$``, ``\\frac``, ``\\begin`` or any other backslash command
  nor a ``$...$`` pair, except in lines that are code of the chapters (their code cells and
  inline code, which print as written);
* the figures are embedded: at least as many images as the single-page build shows (less the
  solutions' in the student's edition);
* the bibliography is there; the page counts are printed.

A unit test (no PDF needed, Chromium only) shows that plotting code, a cell tagged
``figure-code``, prints its figure without its code.
"""

from __future__ import annotations

import functools
import html.parser
import re
import shutil
import statistics
import subprocess
import tempfile
import unicodedata
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from book import pdf as book_pdf
from tests.helpers import BUILD, ROOT, TOC_FILES

PDF_DIR = BUILD / "pdf"
EDITIONS = book_pdf.EDITIONS
SINGLE_PAGE = BUILD / "_build" / "singlehtml" / "flightlib-book.html"
PRINT_CSS = ROOT / "book" / "_ext" / "static" / "flightlib-print.css"
pytestmark = pytest.mark.pdf

RAW_TEX = re.compile(r"\$\$|\\[A-Za-z]{2,}|\$[^$\s][^$]*\$")
#: the lecturer's brief: prose at least 10 pt, code at least 8.5 pt (word heights, which for
#: DejaVu run about 1.16 times the font size: the sizes printed are 10.5 pt and 9 pt)
BODY_PT, CODE_PT = 10.0, 8.5


def _pdf(edition: str) -> Path:
    path = PDF_DIR / book_pdf.pdf_name(edition)
    if not path.exists():
        pytest.fail(f"no {path}: run `make pdf`")
    for tool in ("pdftotext", "pdftohtml", "pdfinfo", "pdftoppm"):
        if not shutil.which(tool):
            pytest.fail(f"{tool} is missing: install poppler-utils (.ci/run does)")
    return path


def _run(*args: str) -> str:
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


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


@functools.cache
def _pages(edition: str) -> tuple[str, ...]:
    return tuple(_run("pdftotext", "-enc", "UTF-8", str(_pdf(edition)), "-").split("\f"))


@functools.cache
def _dests(edition: str) -> dict[str, int]:
    return book_pdf.destinations(_pdf(edition))


def _doc_starts(edition: str) -> list[int]:
    """The first page of each document (the contents link every document's title)."""
    return sorted({p for k, p in _dests(edition).items() if k.startswith("flightlib-doc-")})


def _contents_pages(edition: str) -> range:
    """The contents list: from page 2 to the page before the first document."""
    return range(2, _doc_starts(edition)[0])


def _body(edition: str) -> str:
    """The text of the PDF without its title page and contents (which repeat the headings)."""
    pages = _pages(edition)
    return _norm(" ".join(pages[_doc_starts(edition)[0] - 1:]))


class _Solutions(html.parser.HTMLParser):
    """The prose of each solution of the single-page build (div.solution), math and code out."""

    VOID = {"br", "img", "input", "hr", "meta", "link", "wbr", "source"}

    def __init__(self):
        super().__init__()
        self.depth = 0          # div depth inside the current solution, 0 outside
        self.skip = 0           # inside math, code or the title
        self.solutions: list[list[str]] = []
        self.code: list[str] = []   # each solution's code cells' text
        self.outside: list[str] = []   # the book's text outside the solutions
        self.pre = 0

    def handle_starttag(self, tag, attrs):
        cls = dict(attrs).get("class") or ""
        if self.depth == 0:
            if tag == "div" and "solution" in cls.split():
                self.depth = 1
                self.solutions.append([""])
                self.code.append("")
            return
        if tag == "pre":
            self.pre += 1
        if tag == "div":
            self.depth += 1
        if tag in self.VOID:
            return
        if self.skip or re.search(r"\b(math|highlight|cell_output|admonition-title)\b", cls) \
                or tag in ("code", "pre", "script"):
            if not self.skip:   # the prose around a formula or code is two pieces
                self.solutions[-1].append("")
            self.skip += 1
        if tag == "p":
            self.solutions[-1].append("")

    def handle_endtag(self, tag):
        if self.depth == 0:
            return
        if self.skip and tag not in self.VOID:
            self.skip -= 1
        if tag == "pre":
            self.pre -= 1
        if tag == "div":
            self.depth -= 1
        if tag == "p":
            self.solutions[-1].append("")

    def handle_data(self, data):
        if self.depth and not self.skip:
            self.solutions[-1][-1] += data
        elif self.depth and self.pre:
            self.code[-1] += data
        elif not self.depth:
            self.outside.append(data)


@functools.cache
def _solution_phrases() -> tuple[tuple[str, ...], ...]:
    """Per solution of the book, its runs of plain prose (between formulas and code) of five
    words or more (else of three or more; else, for a solution that is all code, its three
    longest lines of code), less those the book prints outside the solutions too."""
    if not SINGLE_PAGE.exists():
        pytest.fail(f"no {SINGLE_PAGE}: run `make pdf`")
    parser = _Solutions()
    parser.feed(SINGLE_PAGE.read_text(encoding="utf-8"))
    outside = _squash(" ".join(parser.outside))
    phrases = []
    for pieces, code in zip(parser.solutions, parser.code, strict=True):
        runs = [_norm(r).strip(" ,.") for p in pieces for r in re.split(r"[()\[\]:;]", p)]
        long = tuple(r for r in runs if len(r.split()) >= 5)
        # a solution all code: its longest lines
        lines = sorted((_norm(x) for x in code.splitlines()), key=len)[-3:]
        found = long or tuple(r for r in runs if len(r.split()) >= 3) or tuple(lines)
        # a phrase that the book prints outside the solutions too ("see the notes on the
        # sources") tells nothing
        phrases.append(tuple(p for p in found if _squash(p) not in outside))
    return tuple(phrases)


def _squash(text: str) -> str:
    """Text compared by its ASCII letters and digits only: a line break may split or hyphenate
    a word, and pdftotext reads an equation's accents (the dot of a time derivative) into the
    line of prose beside it."""
    return re.sub(r"[^0-9A-Za-z]+", "", _norm(text))


# ---- the title page and the contents -----------------------------------------------------

@pytest.mark.parametrize("edition", EDITIONS)
def test_title_page(edition):
    first = _norm(_pages(edition)[0])
    title = book_pdf.book_title().partition(": ")[0]
    assert title in first
    for source in book_pdf.sources():
        assert _norm(source["title"]) in first, source["key"]
        assert source["author"].split()[-1] in first and source["year"] in first, source["key"]
    assert f"Version {book_pdf.version()}" in first
    assert book_pdf.edition_date() in first
    assert "CC BY 4.0" in first and "MIT" in first
    assert _norm(book_pdf.EDITION_NAMES[edition]) in first


def _contents_entries(edition: str) -> list[tuple[str, str]]:
    """(label, page number or '') of each line of the contents (a wrapped label joined)."""
    pages = _pages(edition)
    lines = []
    for number in _contents_pages(edition):
        text = _run("pdftotext", "-layout", "-enc", "UTF-8", "-f", str(number), "-l",
                    str(number), str(_pdf(edition)), "-")
        lines += [line.strip() for line in text.splitlines() if line.strip()]
    assert pages and lines[0] == "Contents"
    entries, held = [], ""
    for line in lines[1:]:
        if line.isdigit():      # the page's number, in its footer
            continue
        # the number stands apart at the right (-layout keeps the gap); a wrapped label's
        # first line may end in a number of its own ("(Figs. 2.14")
        match = re.match(r"^(.*?)\s{2,}(\d+)$", line)
        if match:
            entries.append((_norm(held + " " + match.group(1)), match.group(2)))
            held = ""
        else:
            held += " " + line
    if held.strip():
        entries.append((_norm(held), ""))
    return entries


@pytest.mark.parametrize("edition", EDITIONS)
def test_contents_numbers_are_the_headings_pages(edition):
    entries = _contents_entries(edition)
    # one entry per document and per section of a chapter (the anchors the contents link)
    linked = [k for k in _dests(edition) if re.match(r"flightlib-(doc|toc)-\d+$", k)]
    assert len(entries) == len(linked), (len(entries), len(linked), entries[:5])
    pages = _pages(edition)
    wrong = []
    for label, number in entries:
        assert number, f"the contents entry {label!r} has no page number"
        # the label's longest piece of plain words (math prints differently in a heading)
        piece = max(re.split(r"[^\w\s',.()-]+", re.sub(r"^[\d.]+\s", "", label)), key=len)
        if _squash(piece) not in _squash(pages[int(number) - 1]):
            wrong.append(f"{label} (p. {number})")
    assert not wrong, f"{len(wrong)} contents entries not on their page: {wrong[:5]}"


@pytest.mark.parametrize("edition", EDITIONS)
def test_contents_lists_every_document(edition):
    contents = " ".join(label for label, _ in _contents_entries(edition))
    for doc in _documents()[1:]:
        title = _fragments(_markdown(doc)[0][0][1])[0]
        assert title in contents, f"the contents list has no entry for {doc.name}: {title}"


# ---- type sizes ---------------------------------------------------------------------------

@functools.cache
def _word_heights(edition: str) -> dict[str, list[float]]:
    """Word heights [pt] by kind: 'body' (prose, DejaVu Serif), 'code' (DejaVu Sans Mono)."""
    path = str(_pdf(edition))
    runs: dict[int, list[tuple[float, float, float, float, str]]] = {}
    root = ET.fromstring(_run("pdftohtml", "-xml", "-i", "-stdout", "-zoom", "1", "-q", path))
    fonts: dict[str, str] = {}
    for page in root.iter("page"):
        # a font's fontspec is listed on the page where it first appears
        fonts.update({f.get("id"): f.get("family") for f in page.iter("fontspec")})
        boxes = []
        for t in page.iter("text"):
            family = fonts.get(t.get("font"), "")
            kind = "code" if "Mono" in family else "body" if "Serif" in family else ""
            top, left = float(t.get("top")), float(t.get("left"))
            boxes.append((left, top, left + float(t.get("width")),
                          top + float(t.get("height")), kind))
        runs[int(page.get("number"))] = boxes
    heights: dict[str, list[float]] = {"body": [], "code": []}
    bbox = _run("pdftotext", "-bbox", path, "-")
    for number, page in enumerate(bbox.split("<page ")[1:], start=1):
        boxes = runs.get(number, [])
        for m in re.finditer(r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" '
                             r'yMax="([\d.]+)">', page):
            x0, y0, x1, y1 = map(float, m.groups())
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
            for left, top, right, bottom, kind in boxes:
                if left <= cx <= right and top <= cy <= bottom:
                    if kind:
                        heights[kind].append(y1 - y0)
                    break
    return heights


@pytest.mark.parametrize("edition", EDITIONS)
def test_type_sizes(edition):
    heights = _word_heights(edition)
    body, code = statistics.median(heights["body"]), statistics.median(heights["code"])
    print(f"\n{edition}: median word height: prose {body:.2f} pt ({len(heights['body'])} "
          f"words), code {code:.2f} pt ({len(heights['code'])} words)")
    # most of the words are prose, and the chapters' code is a good share of the rest
    assert len(heights["body"]) > 10_000 and len(heights["code"]) > 2_000
    assert body >= BODY_PT, f"prose prints at {body:.2f} pt (median word height)"
    assert code >= CODE_PT, f"code prints at {code:.2f} pt (median word height)"


# ---- the solutions ------------------------------------------------------------------------

def test_the_book_has_solutions():
    phrases = _solution_phrases()
    # 22 exercises with solutions in the six chapters; each has a sentence of prose
    assert len(phrases) >= 20 and all(phrases), [i for i, p in enumerate(phrases) if not p]


def test_student_edition_has_no_solution():
    text = _squash(" ".join(_pages("student")))
    found = [p for phrases in _solution_phrases() for p in phrases if _squash(p) in text]
    assert not found, f"{len(found)} solution phrases in the student's edition: {found[:3]}"
    assert "Solutions to the exercises" not in _norm(" ".join(_pages("student")))


def _appendix_pages(edition: str) -> dict[int, int]:
    """Chapter number: the page where its appendix of solutions starts (after the contents)."""
    start = _doc_starts(edition)[0]
    found = {}
    for i, page in enumerate(_pages(edition)[start - 1:], start=start):
        for n in re.findall(r"Solutions to the exercises of chapter (\d+)", _norm(page)):
            found.setdefault(int(n), i)
    return found


def test_lecturer_edition_has_every_solution_after_its_chapter():
    pages = [_squash(p) for p in _pages("lecturer")]
    appendices = _appendix_pages("lecturer")
    assert sorted(appendices) == list(range(1, 7)), appendices
    starts = _doc_starts("lecturer")
    missing, misplaced = [], []
    for number, phrases in enumerate(_solution_phrases(), start=1):
        # a solution is there when most of its phrases are: pdftotext reads a formula's
        # symbols into the prose beside it now and then (it gave "the roll-angle equation ˙ =
        # p" for "the roll-angle equation is [formula]"), which splits a phrase
        located = [[i for i, p in enumerate(pages, start=1) if _squash(phrase) in p]
                   for phrase in phrases]
        if sum(map(bool, located)) < len(phrases) / 2:
            missing.append(f"solution {number}: {phrases[0]}")
        for phrase, where in zip(phrases, located, strict=True):
            if not where:
                continue
            # inside an appendix: after its start, before the next document's first page
            if not any(a <= where[0] < min([s for s in starts if s > a], default=10**6)
                       for a in appendices.values()):
                misplaced.append(f"{phrase[:40]} (p. {where[0]})")
    assert not missing, f"{len(missing)} solution phrases missing: {missing[:3]}"
    assert not misplaced, f"{len(misplaced)} solution phrases outside the appendices: " \
        f"{misplaced[:3]}"


def test_lecturer_appendix_heads_each_solution_with_its_exercise():
    html_text = SINGLE_PAGE.read_text(encoding="utf-8")
    titles = [_norm(re.sub(r"<[^>]+>", "", t)) for t in re.findall(
        r'<div class="solution[^"]*" id="[^"]*">\s*<p class="admonition-title">Solution to'
        r'<a [^>]*>(.*?)</a></p>', html_text, re.DOTALL)]
    assert len(titles) == len(_solution_phrases()), titles
    text = _norm(" ".join(_pages("lecturer")[_doc_starts("lecturer")[0] - 1:]))
    # in the book's order, and each after its own appendix's heading
    position = 0
    for title in titles:
        chapter = re.match(r"Exercise (\d+)\.", title).group(1)
        head = text.find(f"Solutions to the exercises of chapter {chapter}")
        at = text.find(title, max(position, head))
        assert head >= 0 and at > head, f"{title} is not headed in chapter {chapter}'s appendix"
        position = at


def test_lecturer_exercises_give_their_solutions_page():
    pages = _pages("lecturer")
    refs = []
    for number, page in enumerate(pages, start=1):
        for exercise, target in re.findall(
                r"Exercise (\d+\.\d+) .*?Its solution is in the appendix of this chapter, "
                r"page (\d+)", _norm(page)):
            refs.append((number, exercise, int(target)))
    assert len(refs) >= len(_solution_phrases()) - 2, refs   # an exercise split over pages
    wrong = [r for r in refs if r[2] <= r[0] or f"Exercise {r[1]} (" not in
             _norm(pages[r[2] - 1])]
    assert not wrong, f"references to a solution's page that is not its page: {wrong[:5]}"


# ---- pages --------------------------------------------------------------------------------

def _ink_rows(path: Path, dpi: int = 20) -> list[tuple[int, int, int]]:
    """Per page: (first row with ink, last row with ink, rows) above the footer's margin."""
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["pdftoppm", "-r", str(dpi), "-gray", str(path), f"{tmp}/p"],
                       check=True)
        for image in sorted(Path(tmp).glob("p-*.pgm")):
            data = image.read_bytes()
            match = re.match(rb"P5\s+(\d+)\s+(\d+)\s+(\d+)\s", data)
            width, height = int(match.group(1)), int(match.group(2))
            pixels = data[match.end():]
            footer = int(height * (1 - 18 / 297))    # the bottom margin holds the page number
            inked = [y for y in range(footer)
                     if min(pixels[y * width:(y + 1) * width]) < 200]
            out.append((inked[0] if inked else footer, inked[-1] if inked else 0, footer))
    return out


@pytest.mark.parametrize("edition", EDITIONS)
def test_no_page_is_half_empty_inside_a_document(edition):
    rows = _ink_rows(_pdf(edition))
    top = 16 / 297                                   # the top margin
    ends = {s - 1 for s in _doc_starts(edition)} | {len(rows), 1}
    ends |= set(_contents_pages(edition))
    half = []
    for number, (_, last, footer) in enumerate(rows, start=1):
        text_area = footer - top * footer
        filled = (last - top * footer) / text_area
        if number not in ends and filled < 0.5:
            half.append(f"p. {number}: {filled:.0%}")
    print(f"\n{edition}: {len(rows)} pages, {len(half)} more than half empty inside a document")
    assert not half, f"{len(half)} pages more than half empty: {half[:10]}"


@pytest.mark.parametrize("edition", EDITIONS)
def test_page_count_is_printed(edition):
    info = _run("pdfinfo", str(_pdf(edition)))
    count = int(re.search(r"^Pages:\s+(\d+)", info, re.MULTILINE).group(1))
    print(f"\nPDF {_pdf(edition)}: {count} pages")
    assert count >= len(_documents()) + 2      # a title page, the contents, every document


# ---- what the book says -------------------------------------------------------------------

@pytest.mark.parametrize("edition", EDITIONS)
def test_every_heading_is_in_the_text(edition):
    body = _body(edition)
    missing = []
    for doc in _documents():
        for _, heading in _markdown(doc)[0]:
            # hyphens left out of the comparison: pdftotext dropped the one of "Figs. 8-14"
            # in a bold heading (and read "---" in code as "--")
            missing += [f"{doc.name}: {f}" for f in _fragments(heading)
                        if f.replace("-", "") not in body.replace("-", "")]
    assert not missing, f"{len(missing)} heading(s) missing from the PDF: {missing[:8]}"


@pytest.mark.parametrize("edition", EDITIONS)
def test_chapters_are_numbered(edition):
    body = _body(edition)
    chapters = [d for d in _documents() if d.parent.name == "chapters"]
    for number, doc in enumerate(chapters, start=1):
        title = _fragments(_markdown(doc)[0][0][1])[0]
        assert f"{number}. {title}" in body, f"chapter {number} '{title}' is not numbered"


@pytest.mark.parametrize("edition", EDITIONS)
def test_no_raw_tex_outside_code(edition):
    code = []
    for doc in _documents():
        code += _markdown(doc)[1]
    # hyphens left out of the comparison: pdftotext gave "|--|" for a code line's "|---|",
    # and "Figs. 2830" for a wrapped code line's "Figs. 28-30"
    corpus = re.sub(r"-+", "", _norm(" ".join(code)))
    raw = []
    for page_number, page in enumerate(_pages(edition), start=1):
        for line in page.splitlines():
            found = RAW_TEX.search(line)
            if found and re.sub(r"-+", "", _norm(line)) not in corpus:
                raw.append(f"p. {page_number}: {line.strip()[:90]}")
    assert not raw, f"{len(raw)} line(s) with raw TeX in the PDF: {raw[:6]}"


@pytest.mark.parametrize("edition", EDITIONS)
def test_figures_are_embedded(edition):
    if not SINGLE_PAGE.exists():
        pytest.fail(f"no {SINGLE_PAGE}: run `make pdf`")
    html_text = SINGLE_PAGE.read_text(encoding="utf-8")
    image = re.compile(r'<img [^>]*src="(?:_images/|data:image)|<img id="_anim_img')
    figures = len(image.findall(html_text))     # a sweep shows one frame
    if edition == "student":   # the solutions' figures are not printed
        for block in re.findall(r'<div class="solution.*?<section id="solution-content">'
                                r'(.*?)</section>\s*</div>', html_text, re.DOTALL):
            figures -= len(image.findall(block))
    listing = _run("pdfimages", "-list", str(_pdf(edition))).splitlines()[2:]
    images = [row for row in listing if row.split()[2] == "image"]
    print(f"\n{edition}: {len(images)} images embedded for {figures} figures")
    assert figures > 0 and len(images) >= figures


@pytest.mark.parametrize("edition", EDITIONS)
def test_bibliography_is_printed(edition):
    body = _body(edition)
    assert "Bibliography" in body
    assert "Etkin" in body and "Dynamics of Atmospheric Flight" in body


# ---- the print style sheet ----------------------------------------------------------------

def test_plotting_code_prints_its_figure_only(tmp_path):
    """A cell tagged ``figure-code`` (myst-nb's class ``tag_figure-code``) prints its output
    and not its input; an untagged cell prints both."""
    from playwright.sync_api import sync_playwright

    from book.browser import launch

    cell = ('<div class="cell docutils container {tag}"><div class="cell_input docutils '
            'container"><pre id="{name}-in">plt.plot(x)</pre></div><div class="cell_output '
            'docutils container"><p id="{name}-out">the figure</p></div></div>')
    (tmp_path / "print.css").write_text(PRINT_CSS.read_text(encoding="utf-8"))
    (tmp_path / "page.html").write_text(
        '<html><head><link rel="stylesheet" href="print.css"></head><body>'
        + cell.format(tag="tag_figure-code", name="plot")
        + cell.format(tag="", name="compute") + "</body></html>")
    with sync_playwright() as p:
        browser = launch(p)
        page = browser.new_page()
        page.goto((tmp_path / "page.html").as_uri())
        page.emulate_media(media="print")
        shown = page.evaluate("""ids => ids.map(id => document.getElementById(id)
            .getClientRects().length > 0)""", ["plot-in", "plot-out", "compute-in",
                                               "compute-out"])
        browser.close()
    assert shown == [False, True, True, True]
