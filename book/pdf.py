"""Print the single-page build of the book to one PDF with Debian Chromium (``make pdf``).

Usage: ``python -m book.pdf SINGLEHTML_DIR OUT.pdf``

The folder is what ``jupyter-book build --builder singlehtml`` writes: every page of the table
of contents in one ``index.html``. It is served on loopback and opened in headless Chromium
(the same /usr/bin/chromium as the browser tests); once MathJax has typeset every equation
and the fonts and images have loaded, the script marks each document of the book so that the
print style sheet (book/_ext/static/flightlib-print.css) starts it on a new page, writes a
contents list of the chapters and their sections after the front page, and prints A4 pages
with page numbers and a PDF outline. The explorers' sweeps print as their first frame.
"""

from __future__ import annotations

import functools
import http.server
import sys
import threading
from pathlib import Path

from book.browser import launch

#: runs in the page: one class per document, and the contents list
PREPARE = r"""() => {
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
  const text = h => h.textContent.replace(/#$/, '').trim();
  const heading = el => el.querySelector(':scope > h1, :scope > h2, :scope > h3');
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
    const item = document.createElement('li');
    const link = document.createElement('a');
    link.href = '#' + section.id;
    link.textContent = text(h);
    item.appendChild(link);
    const subs = Array.from(section.querySelectorAll(':scope > section')).map(heading)
        .filter(x => x);
    if (subs.length && section.querySelector('.section-number')) {
      const sublist = document.createElement('ol');
      for (const sh of subs) {
        const sub = document.createElement('li');
        const a = document.createElement('a');
        a.href = '#' + sh.parentElement.id;
        a.textContent = text(sh);
        sub.appendChild(a);
        sublist.appendChild(sub);
      }
      item.appendChild(sublist);
    }
    list.appendChild(item);
    count += 1;
  }
  nav.appendChild(list);
  const first = docs[0].closest('.toctree-wrapper') || docs[0];
  first.before(nav);
  // a printed page cannot be clicked: open the collapsed outputs
  document.querySelectorAll('details.above-output, details.below-input').forEach(
      d => d.setAttribute('open', ''));
  return [sections.length, count];
}"""

FOOTER = ('<div style="font-size:8pt;width:100%;text-align:center;color:#333">'
          '<span class="pageNumber"></span> / <span class="totalPages"></span></div>')


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def single_page(folder: Path) -> Path:
    """The one page of the single-page build, copied to the top of ``folder``.

    With the root document in a subfolder (``book/intro``), Sphinx writes it as
    ``book/intro.html`` but with links relative to the top folder, and ``index.html`` as a
    redirect to it; the copy at the top has its links resolve.
    """
    import re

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


def print_pdf(folder: Path, out: Path) -> tuple[int, int]:
    """Print the single-page build in ``folder`` to ``out``; return (documents, chapters)."""
    from playwright.sync_api import sync_playwright

    name = single_page(folder).name
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/{name}"
    try:
        with sync_playwright() as p:
            browser = launch(p)
            page = browser.new_page(viewport={"width": 1100, "height": 1400})
            page.set_default_timeout(600_000)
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
            docs, chapters = page.evaluate(PREPARE)
            page.emulate_media(media="print")
            out.parent.mkdir(parents=True, exist_ok=True)
            page.pdf(path=str(out), format="A4", print_background=True, outline=True,
                     tagged=True, display_header_footer=True,
                     header_template="<span></span>", footer_template=FOOTER,
                     margin={"top": "16mm", "bottom": "18mm", "left": "15mm", "right": "15mm"})
            browser.close()
    finally:
        server.shutdown()
        server.server_close()
    return docs, chapters


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__)
        return 2
    docs, chapters = print_pdf(Path(argv[0]), Path(argv[1]))
    print(f"wrote {argv[1]}: {docs} documents, {chapters} entries in the contents")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
