"""Print the single-page build of the book as two PDFs to hand out (``make pdf``).

Usage: ``python -m book.pdf SINGLEHTML_DIR OUT_DIR``

writes ``OUT_DIR/flightlib-student.pdf`` (the exercises without their solutions) and
``OUT_DIR/flightlib-lecturer.pdf`` (each chapter's solutions gathered in an appendix at the
chapter's end, each headed with its exercise's number and title and linked back to it).

The folder is what ``jupyter-book build --builder singlehtml`` writes: every page of the table
of contents in one ``index.html``. It is served on loopback and opened in headless Chromium
(the same /usr/bin/chromium as the browser tests); once MathJax has typeset every equation
and the fonts and images have loaded, the script (in the page, :data:`PREPARE`)

* marks each document of the book so that the print style sheet
  (book/_ext/static/flightlib-print.css) starts it on a new page;
* takes the solutions out of the DOM (student) or moves them into the appendices (lecturer);
* puts a title page first (:func:`title_page`: the title, the four sources from
  book/references.bib, the version from pyproject.toml, the date of the last commit, the
  licences, the edition) and a contents list after it;

and prints A4 pages with page numbers and a PDF outline. Chromium's print has no
``target-counter()``, so the contents' page numbers come from a first print: each entry's
heading carries an anchor that the contents link to, Chromium writes a named destination for
each such anchor, ``pdfinfo -dests`` gives its page, the numbers are written into the contents
(in a box of reserved width, so the list keeps its length) and the book is printed again. The
explorers' sweeps print as their first frame.
"""

from __future__ import annotations

import datetime
import functools
import html
import http.server
import re
import subprocess
import sys
import tempfile
import threading
import tomllib
from pathlib import Path

from book.browser import launch

ROOT = Path(__file__).resolve().parent.parent
EDITIONS = ("student", "lecturer")
#: the four sources the book works through, in the order of its chapters (references.bib keys)
SOURCES = ("etkin1972", "mclean1990", "barlow1970", "hayes1967")


def pdf_name(edition: str) -> str:
    """The file name of an edition's PDF (``flightlib-student.pdf``)."""
    return f"flightlib-{edition}.pdf"


#: runs in the page with {edition, titlePage}: returns [documents, contents entries, solutions]
PREPARE = r"""({edition, titlePage}) => {
  // in the single-page build each document follows a <span id="document-NAME"> marker, its
  // title one heading level below the front page's (h2), its sections one below that
  const docs = Array.from(document.querySelectorAll('span[id^="document-"]'));
  const sections = [];
  for (const marker of docs) {
    let el = marker.nextElementSibling;
    while (el && el.tagName !== 'SECTION') el = el.nextElementSibling;
    if (el) { el.classList.add('flightlib-doc'); sections.push(el); }
  }
  if (!sections.length) throw new Error('no documents found in the single-page build');
  const front = document.querySelector('section:not(.flightlib-doc)');
  if (front) { front.classList.add('flightlib-doc'); sections.unshift(front); }
  const squash = s => s.replace(/\s+/g, ' ').trim();
  const text = h => squash(h.textContent.replace(/#$/, ''));
  const heading = el => el.querySelector(':scope > h1, :scope > h2, :scope > h3');

  // the solutions (sphinx-exercise: div.solution, its code cells inside it)
  const solutions = Array.from(document.querySelectorAll('div.solution.admonition'));
  let moved = 0;
  if (edition === 'student') {
    solutions.forEach(s => s.remove());
    moved = solutions.length;
  } else {
    for (const chapter of sections) {
      // the chapters are the numbered documents (the front page holds them all)
      const number = chapter.querySelector(':scope > h2 .section-number');
      if (!number) continue;
      const mine = solutions.filter(s => chapter.contains(s));
      if (!mine.length) continue;
      const n = number.textContent.replace(/[.\s]+$/, '').trim();
      const appendix = document.createElement('section');
      appendix.className = 'flightlib-solutions';
      appendix.id = 'flightlib-solutions-' + n;
      const h = document.createElement('h3');
      h.textContent = 'Solutions to the exercises of chapter ' + n;
      appendix.appendChild(h);
      for (const solution of mine) {
        const link = solution.querySelector('.admonition-title a[href*="#"]');
        const target = link ? link.getAttribute('href').split('#').pop() : null;
        const exercise = target && chapter.querySelector('[id="' + target + '"]');
        const title = exercise ? exercise.querySelector(':scope > .admonition-title') : null;
        const label = title ? squash(title.textContent) : squash(link ? link.textContent : '');
        const head = document.createElement('h4');
        head.className = 'flightlib-solution-title';
        const back = document.createElement('a');
        back.href = '#' + target;
        back.textContent = label;
        head.appendChild(back);
        const oldTitle = solution.querySelector(':scope > .admonition-title');
        if (oldTitle) oldTitle.remove();
        solution.classList.remove('dropdown');
        solution.classList.add('flightlib-moved');
        appendix.appendChild(head);
        appendix.appendChild(solution);
        if (exercise) {   // and forward, from the exercise to its solution and its page
          head.id = 'flightlib-solution-' + target;
          const note = document.createElement('p');
          note.className = 'flightlib-solution-ref';
          const a = document.createElement('a');
          a.href = '#' + head.id;
          a.textContent = 'Its solution is in the appendix of this chapter, page ';
          const box = document.createElement('span');
          box.className = 'flightlib-page-box';
          box.dataset.pageOf = head.id;
          a.appendChild(box);
          note.appendChild(a);
          exercise.appendChild(note);
        }
        moved += 1;
      }
      chapter.appendChild(appendix);
    }
  }

  // the contents: each entry links to its heading, given an id (the sections' ids repeat in
  // the documents of the single-page build); the page number box is filled after a print
  let anchors = 0;
  const anchor = (h, doc) => {
    if (!h.id) h.id = (doc ? 'flightlib-doc-' : 'flightlib-toc-') + (++anchors);
    return h.id;
  };
  const entry = (h, cls) => {
    const item = document.createElement('li');
    item.className = cls;
    const link = document.createElement('a');
    link.href = '#' + anchor(h, cls === 'flightlib-toc-doc');
    const label = document.createElement('span');
    label.className = 'flightlib-toc-label';
    label.textContent = text(h);
    const leader = document.createElement('span');
    leader.className = 'flightlib-toc-leader';
    const page = document.createElement('span');
    page.className = 'flightlib-toc-page flightlib-page-box';
    page.dataset.pageOf = link.getAttribute('href').slice(1);
    link.append(label, leader, page);
    item.appendChild(link);
    return item;
  };
  const nav = document.createElement('nav');
  nav.id = 'flightlib-contents';
  nav.className = 'flightlib-doc';
  nav.setAttribute('aria-label', 'Contents');
  const title = document.createElement('h2');
  title.textContent = 'Contents';
  nav.appendChild(title);
  const list = document.createElement('ol');
  let count = 0;
  for (const section of sections) {
    const h = heading(section);
    if (!h) continue;
    const item = entry(h, 'flightlib-toc-doc');
    const subs = Array.from(section.querySelectorAll(':scope > section')).map(heading)
        .filter(x => x);
    if (subs.length && h.querySelector('.section-number')) {
      const sublist = document.createElement('ol');
      for (const sh of subs) sublist.appendChild(entry(sh, 'flightlib-toc-section'));
      item.appendChild(sublist);
    }
    list.appendChild(item);
    count += 1;
  }
  nav.appendChild(list);

  const cover = document.createElement('section');
  cover.id = 'flightlib-title-page';
  cover.className = 'flightlib-doc';
  cover.innerHTML = titlePage;
  const start = sections[0];
  start.before(cover);
  start.before(nav);
  // a printed page cannot be clicked: open the collapsed outputs
  document.querySelectorAll('details.above-output, details.below-input, details.above-input')
      .forEach(d => d.setAttribute('open', ''));
  return [sections.length, count, moved];
}"""

#: runs in the page laid out at the width of the printed column: an equation or a table
#: wider than the column is set in a smaller size to fit it (Chromium would otherwise shrink
#: every page to the widest line: the body printed at 7.5 pt); code wraps (pre-wrap), so a
#: line of code never needs it. Returns [elements scaled, smallest scale, what still overflows]
FIT = r"""() => {
  const width = document.documentElement.clientWidth;
  let scaled = 0, smallest = 1;
  const overflowing = () => Array.from(document.querySelectorAll('body *')).filter(el => {
    if (el.closest('mjx-assistive-mml, pre')) return false;   // hidden MathML; code wraps
    const r = el.getBoundingClientRect();
    return r.width > 0 && r.right > width + 1;
  });
  for (let pass = 0; pass < 4; pass++) {
    const boxes = new Map();
    for (const el of overflowing()) {
      const box = el.closest('table') || el.closest('mjx-container');
      if (!box) continue;
      boxes.set(box, Math.max(boxes.get(box) || 0, el.getBoundingClientRect().right));
    }
    if (!boxes.size) break;
    for (const [box, right] of boxes) {
      const left = box.getBoundingClientRect().left;
      const f = Math.floor(100 * (width - left) / (right - left)) / 100;
      const size = parseFloat(getComputedStyle(box).fontSize);
      box.style.fontSize = (size * f) + 'px';
      scaled += 1;
      smallest = Math.min(smallest, f);
    }
  }
  const over = overflowing().filter(el => !Array.from(el.children).some(
      c => c.getBoundingClientRect().right > width + 1));
  return [scaled, smallest, over.slice(0, 10).map(
      el => el.tagName + ' ' + (el.textContent || '').trim().slice(0, 60))];
}"""

#: fills the boxes of page numbers (the contents', the exercises' references to their
#: solutions) from {anchor id: page}; returns the ids that have no page
NUMBER = r"""(pages) => {
  const missing = [];
  for (const box of document.querySelectorAll('.flightlib-page-box')) {
    const id = box.dataset.pageOf;
    if (!(id in pages)) missing.push(id);
    box.textContent = pages[id] || '';
  }
  return missing;
}"""

#: prints after the first that may be needed before the contents' numbers hold (see
#: print_edition: every other print agrees with the first)
PASSES = 4
#: the printed column [CSS px]: A4's 210 mm less the print style sheet's 20 mm margins
COLUMN_PX = round((210 - 2 * 20) / 25.4 * 96)

FOOTER = ('<div style="font-size:9pt;width:100%;text-align:center;color:#333">'
          '<span class="pageNumber"></span></div>')


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def _bib_entries(path: Path) -> dict[str, dict[str, str]]:
    """The fields of each entry of a BibTeX file (braces and TeX escapes taken out)."""
    entries = {}
    for match in re.finditer(r"@\w+\{([^,\s]+),(.*?)\n\}", path.read_text(encoding="utf-8"),
                             re.DOTALL):
        fields = {}
        for name, value in re.findall(r"(\w+)\s*=\s*\{(.*)\},?\s*$", match.group(2),
                                      re.MULTILINE):
            value = value.replace(r"\&", "&").replace("--", "\u2013")
            value = re.sub(r"\\'(\w)", lambda m: m.group(1) + "\u0301", value)
            fields[name.lower()] = value.replace("{", "").replace("}", "")
        entries[match.group(1)] = fields
    return entries


def _author(name: str) -> str:
    """``Etkin, Bernard`` as ``Bernard Etkin``; a corporate author as written."""
    last, comma, first = name.partition(", ")
    return f"{first} {last}" if comma else name


def sources(bib: Path = ROOT / "book" / "references.bib") -> list[dict[str, str]]:
    """The four sources (author, title, year, publisher or institution) from the bibliography."""
    entries = _bib_entries(bib)
    out = []
    for key in SOURCES:
        entry = entries[key]
        where = entry.get("publisher") or entry.get("institution", "")
        if entry.get("type"):
            where = f"{entry['type']}, {where}"
        out.append({"key": key, "author": _author(entry["author"]), "title": entry["title"],
                    "year": entry["year"], "where": where})
    return out


def version(root: Path = ROOT) -> str:
    """The version of pyproject.toml."""
    with open(root / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["project"]["version"]


def edition_date(root: Path = ROOT) -> str:
    """The commit date of HEAD (YYYY-MM-DD), or today's outside a git checkout."""
    try:
        out = subprocess.run(["git", "log", "-1", "--format=%cs"], cwd=root, check=True,
                             capture_output=True, text=True).stdout.strip()
        if re.fullmatch(r"\d{4}-\d{2}-\d{2}", out):
            return out
    except (OSError, subprocess.CalledProcessError):
        pass
    return datetime.date.today().isoformat()


def book_title(root: Path = ROOT) -> str:
    """The title of book/_config.yml."""
    match = re.search(r'^title:\s*"?(.*?)"?\s*$', (root / "book" / "_config.yml").read_text(
        encoding="utf-8"), re.MULTILINE)
    return match.group(1)


EDITION_NAMES = {"student": "Student's edition",
                 "lecturer": "Lecturer's edition, with the solutions of the exercises"}
EDITION_NOTES = {
    "student": "The exercises are printed without their solutions.",
    "lecturer": "Each chapter's solutions follow it, in an appendix "
                "(\u201cSolutions to the exercises of chapter N\u201d).",
}


def title_page(edition: str, root: Path = ROOT) -> str:
    """The HTML of the title page of an edition."""
    esc = html.escape
    title, _, subtitle = book_title(root).partition(": ")
    items = "".join(
        f'<li><span class="flightlib-source-author">{esc(s["author"])}</span>, '
        f'<cite>{esc(s["title"])}</cite>, {esc(s["where"])}, {esc(s["year"])}.</li>'
        for s in sources(root / "book" / "references.bib"))
    return (
        f'<h1 class="flightlib-title">{esc(title)}</h1>'
        f'<p class="flightlib-subtitle">{esc(subtitle)}</p>'
        f'<p class="flightlib-edition">{esc(EDITION_NAMES[edition])}</p>'
        f'<p class="flightlib-edition-note">{esc(EDITION_NOTES[edition])}</p>'
        '<p class="flightlib-sources-head">The theory of flight in a turbulent atmosphere '
        'from four sources:</p>'
        f'<ol class="flightlib-sources">{items}</ol>'
        f'<p class="flightlib-version">Version {esc(version(root))}, '
        f'{esc(edition_date(root))}</p>'
        '<p class="flightlib-licence">Licence: the text and figures are under the Creative '
        'Commons Attribution 4.0 International licence (CC BY 4.0, the file LICENSE-text); '
        'the code, flightlib and the chapters\u2019 code cells, is under the MIT licence '
        '(the file LICENSE). Short passages of the four sources are quoted as evidence for '
        'the numbers the book reproduces; they remain their authors\u2019.</p>')


def single_page(folder: Path) -> Path:
    """The one page of the single-page build, copied to the top of ``folder``.

    With the root document in a subfolder (``book/intro``), Sphinx writes it as
    ``book/intro.html`` but with links relative to the top folder, and ``index.html`` as a
    redirect to it; the copy at the top has its links resolve.
    """
    index = folder / "index.html"
    if not index.exists():
        raise SystemExit(f"no single-page build at {folder}: run `make pdf`")
    text = index.read_text(encoding="utf-8")
    redirect = re.search(r'http-equiv="Refresh" content="0; url=([^"]+)"', text)
    if redirect:
        text = (folder / redirect.group(1)).read_text(encoding="utf-8")
    page = folder / "flightlib-book.html"
    page.write_text(text, encoding="utf-8")
    return page


def destinations(pdf: Path) -> dict[str, int]:
    """Each named destination of ``pdf`` (Chromium writes one per linked anchor): its page."""
    out = subprocess.run(["pdfinfo", "-dests", str(pdf)], check=True, capture_output=True,
                         text=True).stdout
    return {m.group(2): int(m.group(1))
            for m in re.finditer(r'^\s*(\d+)\s+\[.*\]\s+"(.*)"\s*$', out, re.MULTILINE)}


def _print(page, out: Path) -> None:
    page.pdf(path=str(out), format="A4", print_background=True, outline=True, tagged=True,
             display_header_footer=True, header_template="<span></span>",
             footer_template=FOOTER, prefer_css_page_size=True)


def _load(page, url: str) -> None:
    page.goto(url, wait_until="load")
    page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise")
    page.evaluate("MathJax.startup.promise")
    untypeset = page.evaluate("""Array.from(document.querySelectorAll('.math'))
        .filter(el => !el.querySelector('mjx-container')).length""")
    if untypeset:
        raise SystemExit(f"{untypeset} equations were not typeset")
    page.evaluate("window.scrollTo(0, document.body.scrollHeight)")
    page.wait_for_function("""Array.from(document.images)
        .every(img => img.complete && img.naturalWidth > 0)""")
    page.evaluate("document.fonts.ready.then(() => true)")


def print_edition(page, url: str, edition: str, out: Path) -> dict:
    """Print one edition to ``out`` (twice or more: then with the contents' page numbers)."""
    _load(page, url)
    docs, entries, solutions = page.evaluate(
        PREPARE, {"edition": edition, "titlePage": title_page(edition)})
    page.emulate_media(media="print")
    page.set_viewport_size({"width": COLUMN_PX, "height": 1400})
    scaled, smallest, over = page.evaluate(FIT)
    if over:   # Chromium will shrink every page to fit these
        print(f"{edition}: wider than the printed column: {over}", file=sys.stderr)
    page.evaluate("document.fonts.ready.then(() => true)")
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        first = Path(tmp) / "first.pdf"
        _print(page, first)
        pages = destinations(first)
    missing = page.evaluate(NUMBER, pages)
    if missing:
        raise SystemExit(f"{edition}: no page found for the anchors {missing[:5]}")
    # printed again until every anchor is on the page its number says. The numbers' box has
    # a reserved width, so they move nothing; but Chromium's prints of one unchanged page
    # alternate between two layouts that differ by a line here and there (two headings at
    # the foot of a page moved to the next in every other print), so the print that agrees
    # with the first is kept
    passes = 1
    for _ in range(PASSES):
        passes += 1
        _print(page, out)
        printed = destinations(out)
        moved = {k: (pages.get(k), v) for k, v in printed.items()
                 if k.startswith("flightlib-") and pages.get(k) != v}
        if not moved:
            break
    else:
        raise SystemExit(f"{edition}: headings moved between the prints: {moved}")
    return {"documents": docs, "entries": entries, "solutions": solutions,
            "equations_scaled": scaled, "smallest_scale": smallest, "passes": passes}


def print_pdfs(folder: Path, out_dir: Path, editions=EDITIONS) -> dict[str, dict]:
    """Print every edition of the single-page build in ``folder`` into ``out_dir``."""
    from playwright.sync_api import sync_playwright

    name = single_page(folder).name
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/{name}"
    done = {}
    try:
        with sync_playwright() as p:
            browser = launch(p)
            for edition in editions:
                page = browser.new_page(viewport={"width": 1100, "height": 1400})
                page.set_default_timeout(600_000)
                done[edition] = print_edition(page, url, edition, out_dir / pdf_name(edition))
                page.close()
            browser.close()
    finally:
        server.shutdown()
        server.server_close()
    return done


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__)
        return 2
    out_dir = Path(argv[1])
    for edition, info in print_pdfs(Path(argv[0]), out_dir).items():
        print(f"wrote {out_dir / pdf_name(edition)}: {info['documents']} documents, "
              f"{info['entries']} entries in the contents, {info['solutions']} solutions "
              f"{'in appendices' if edition == 'lecturer' else 'removed'}, "
              f"{info['equations_scaled']} equations and tables set smaller to fit the column "
              f"(down to {info['smallest_scale']:.0%}), {info['passes']} prints")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
