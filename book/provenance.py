"""What backs a chapter's numbers: its check calls' kinds and quotes, and the numbers in its prose.

Run from the repository root while working on a chapter::

    python -m book.provenance chapters/NN-name.md [EXECUTED.ipynb]

It lists every problem the tests (``tests/test_provenance.py``, ``tests/test_check_kinds.py``)
would find: a check call whose kind lacks what backs it, a source check whose expected value is
not written in its quote or whose quote is not in the source texts, and every decimal number,
percentage or multiple in the chapter's prose that the chapter neither computes nor prints nor
quotes. The executed notebook defaults to the book build's (``build/_build/jupyter_execute``)
when it is newer than the chapter; otherwise the chapter is executed first.

The rules
---------
* A check call passes ``kind``, and what the kind takes, by name, as literals: ``"source"``
  takes ``quote`` and ``reference``, ``"reconstruction"`` takes ``reference``,
  ``"cross-check"`` takes ``route``.
* A source check's ``expected`` is a literal number (or a list/tuple of them), and each
  number, as typed, is written in ``quote`` (a complex literal ``-0.373 + 0.889j`` by its parts).
  The quote has at most ``QUOTE_WORDS`` words and, whitespace aside, occurs in one of the source
  texts: the scanned excerpts, which are not part of the repository (they are the publishers'
  texts); ``$FLIGHTLIB_SOURCES`` names their folder where a maintainer has them.
* Prose numbers: in each markdown cell, outside math, code spans, directive options, labels,
  citations and link targets, every number with a decimal point or an exponent, and every
  number written as a percentage (``%``, "per cent") or a multiple ("times", "-fold", "x"),
  must be backed: written in the chapter's code (comments aside) or printed in its outputs,
  as the same value or rounded to the digits the prose shows; a percentage must be printed
  as a percentage (followed by % or "per cent" in the code's strings or the outputs).
  A number left unprinted on purpose (a datum the prose states and no computation uses) is
  named in the chapter itself, in a comment ``<!-- unprinted: NUMBER: why -->`` beside it;
  at most ``MAX_UNPRINTED`` a chapter. Numbers that name things are not read: equation labels
  such as (2.6,45) or (3.12), and numbers after a word that introduces a reference (section,
  Fig., Table, eq., p., chapter, Exercise, Appendix, an author's name ...), with the ranges
  and lists that follow it.
* The source notes: "OCR" is written only in a chapter's closing section "Notes on the
  sources", and never in an exercise.
"""

from __future__ import annotations

import ast
import io
import math
import os
import re
import sys
import tokenize
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXECUTED = ROOT / "build" / "_build" / "jupyter_execute" / "chapters"
#: The heading of each chapter's section of source notes.
NOTES_HEADING = "Notes on the sources"

#: The most prose numbers a chapter may leave unprinted, each named with its reason.
MAX_UNPRINTED = 5
_UNPRINTED = re.compile(r"<!--\s*unprinted:\s*([^:\s]+)\s*:\s*(.*?)\s*-->", re.S)

_REF_WORDS = (
    r"Figs?\.|Figures?|Tables?|[Ee]qs?\.|[Ee]quations?|[Ss]ections?|[Ss]ecs?\.|§|pp?\.|"
    r"[Pp]ages?|[Cc]hapters?|[Cc]h\.|Exercises?|exercises?|Examples?|Appendix|Appendices|"
    r"[Ii]tems?|Problems?|[Nn]otes?|[Pp]aragraphs?|[Ss]teps?|[Vv]ersions?|[Ll]ines?|"
    r"[Cc]onclusions?|Etkin|McLean|Barlow|Hayes|Etkin's|McLean's|Barlow's|Hayes's|[Cc]ase|"
    r"[Ff]light condition|FC|[Rr]efs?\.|Python|matplotlib|numpy|scipy|ipywidgets|python-control")
_REF_CHAIN = re.compile(
    rf"(?:{_REF_WORDS})\s*(?:\(?\s*[A-Z]?\d+(?:[.,]\d+)*[a-z]?\)?"
    r"(?:\s*(?:-|–|—|,|and|to|or|&)\s*\(?[A-Z]?\d+(?:[.,]\d+)*[a-z]?\)?)*)")
# equation labels: Etkin's (2.6,45) and (3.3,29a), McLean's (3.12), Barlow's (59)
_EQ_LABEL = re.compile(r"\(\s*[1-9]\d?(?:\.\d{1,3})?(?:\s*,\s*\d+[a-z]?)?[a-z]?\s*\)")
_DECIMAL = r"\d*\.\d+(?:[eE][-+−]?\d+)?|\d+[eE][-+−]?\d+"
_AMOUNT = r"\d+(?:\.\d+)?"
_PERCENT = re.compile(rf"({_AMOUNT})(?:\s*(?:-|–|to|and)\s*({_AMOUNT}))?\s*(?:%|per\s*cent\b|"
                      r"percent\b)")
_MULTIPLE = re.compile(rf"({_AMOUNT})(?:\s*(?:-|–|to|and)\s*({_AMOUNT}))?\s*(?:times\b|-fold\b|"
                       r"x\b|×)")
_NUMBER_IN_PROSE = re.compile(rf"(?<![\w.])(?:{_DECIMAL})(?![\w.]*\d)")
_NUMBER_ANYWHERE = re.compile(r"\d*\.?\d+(?:[eE][-+−]?\d+)?")


@dataclass(frozen=True)
class Problem:
    """One thing a reader could not check."""

    chapter: str
    where: str
    what: str

    def __str__(self) -> str:
        return f"{self.chapter} {self.where}: {self.what}"


# ---------------------------------------------------------------------------- the cells
def read_cells(chapter: Path):
    """(number, cell) of every cell of a MyST chapter, as jupytext reads it."""
    import jupytext

    return list(enumerate(jupytext.read(chapter, fmt="md:myst").cells))


def _python(cell_source: str) -> str:
    return "\n".join(line for line in cell_source.splitlines()
                     if not line.lstrip().startswith(("%", "!")))


def check_calls(chapter: Path):
    """(cell number, call node, the call's source) for every ``check(...)`` in the code cells."""
    for k, cell in read_cells(chapter):
        if cell.cell_type != "code":
            continue
        source = _python(cell.source)
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) \
                    and node.func.id == "check":
                yield k, node, ast.get_source_segment(source, node)


# ------------------------------------------------------------------------ check calls
def _literal_parts(node, segment: str) -> list[str] | None:
    """The numbers of a literal ``expected`` as typed (a complex one by its parts), or None."""
    try:
        value = ast.literal_eval(node)
    except ValueError:
        return None

    def numeric(v):
        if isinstance(v, (list, tuple)):
            return len(v) > 0 and all(numeric(x) for x in v)
        return isinstance(v, (int, float, complex)) and not isinstance(v, bool)

    if not numeric(value):
        return None
    return [m.group(0) for m in _NUMBER_ANYWHERE.finditer(segment)]


def normalise(text: str) -> str:
    """Whitespace folded to single spaces: how a quote is looked up in a source text."""
    return " ".join(text.split())


def source_texts(folder: Path | None = None) -> list[str] | None:
    """The source texts (``*.txt`` in ``folder``, default ``$FLIGHTLIB_SOURCES``), whitespace
    folded; None when no folder is given or it is not there."""
    if folder is None:
        folder = os.environ.get("FLIGHTLIB_SOURCES", "").strip()
        if not folder:
            return None
    if not Path(folder).is_dir():
        return None
    return [normalise(p.read_text(errors="replace")) for p in sorted(Path(folder).glob("*.txt"))]


def check_problems(chapter: Path, sources: list[str] | None = None) -> list[Problem]:
    """Every check call of ``chapter`` whose kind lacks what backs it (see the module's rules).

    ``sources`` are the source texts a quote must occur in; None skips that part.
    """
    from flightlib.checks import KINDS, QUOTE_WORDS

    takes = {"source": {"quote", "reference"}, "reconstruction": {"reference"},
             "cross-check": {"route"}}
    found = []
    name = Path(chapter).name
    for k, call, segment in check_calls(chapter):
        where = f"cell {k}: {segment.splitlines()[0]}"
        kw = {w.arg: w.value for w in call.keywords}
        if None in kw:
            found.append(Problem(name, where, "pass kind and what backs it by name, not **"))
            continue
        args = list(call.args)
        computed = args[1] if len(args) > 1 else kw.get("computed")
        expected = args[2] if len(args) > 2 else kw.get("expected")
        kind = kw.get("kind")
        if not (isinstance(kind, ast.Constant) and kind.value in KINDS):
            found.append(Problem(name, where, f"kind must be one of {KINDS}, as a literal"))
            continue
        kind = kind.value
        if computed is not None and expected is not None \
                and ast.dump(computed) == ast.dump(expected):
            found.append(Problem(name, where, "compares an expression with itself"))
        for arg in sorted(takes[kind]):
            node = kw.get(arg)
            text = isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and node.value.strip()
            if not (text or isinstance(node, ast.JoinedStr)):
                found.append(Problem(name, where, f"a {kind} check gives {arg}= as text"))
        for arg in sorted({"quote", "reference", "route", "ref"} - takes[kind]):
            if arg in kw:
                found.append(Problem(name, where, f"a {kind} check takes no {arg}="))
        if kind != "source":
            continue
        parts = None
        if expected is not None:
            source = _python(read_cells(chapter)[k][1].source)
            parts = _literal_parts(expected, ast.get_source_segment(source, expected))
        if not parts:
            found.append(Problem(name, where, "a source check's expected value is the printed "
                                              "number, typed as a literal"))
            continue
        quote = kw.get("quote")
        if not (isinstance(quote, ast.Constant) and isinstance(quote.value, str)):
            continue  # reported above
        quote = normalise(quote.value)
        if len(quote.split()) > QUOTE_WORDS:
            found.append(Problem(name, where, f"quote has {len(quote.split())} words; at most "
                                              f"{QUOTE_WORDS}"))
        quoted = {m.group(0) for m in _NUMBER_ANYWHERE.finditer(quote)}
        for part in parts:
            if part not in quoted:
                found.append(Problem(name, where, f"expected's {part} is not written in the "
                                                  f"quote {quote!r}"))
        if sources is not None and not any(quote in text for text in sources):
            found.append(Problem(name, where, f"quote not found in the source texts: "
                                              f"{quote!r}"))
    return found


# ------------------------------------------------------------------------ prose numbers
def _strip_markdown(text: str) -> str:
    """The prose of a markdown cell: math, code, options, labels, link targets blanked out."""
    text = re.sub(r"<!--.*?-->", " ", text, flags=re.S)
    text = re.sub(r"(?ms)^(`{3,}|~{3,})\{?(?:math|code|code-block|raw)\b.*?^\1\s*$", " ", text)
    text = re.sub(r"\$\$.*?\$\$", " ", text, flags=re.S)
    text = re.sub(r"(?<!\\)\$(?:\\\$|[^$])+?(?<!\\)\$", " ", text)
    text = re.sub(r"(?m)^\s*:[\w-]+:.*$", " ", text)           # directive options
    text = re.sub(r"(?m)^\s*\(\S+\)=\s*$", " ", text)          # (label)=
    text = re.sub(r"(?m)^\s*(`{3,}|~{3,}).*$", " ", text)      # directive fences
    text = re.sub(r"`[^`]*`", " ", text)                       # code spans, roles' targets
    text = re.sub(r"\]\([^)]*\)", "]", text)                   # link targets
    text = re.sub(r"<[^>]+>", " ", text)                       # HTML tags
    return text


def _reference_spans(text: str) -> list[tuple[int, int]]:
    spans = [m.span() for m in _REF_CHAIN.finditer(text)]
    spans += [m.span() for m in _EQ_LABEL.finditer(text)]
    return spans


def prose_numbers(markdown: str) -> list[tuple[str, str]]:
    """(number as written, kind) for each number a markdown cell's prose states.

    The kind is ``"decimal"``, ``"percent"`` or ``"multiple"``.
    """
    text = _strip_markdown(markdown)
    skip = _reference_spans(text)

    def free(span):
        return not any(a <= span[0] and span[1] <= b for a, b in skip)

    found, taken = [], []
    for pattern, kind in ((_PERCENT, "percent"), (_MULTIPLE, "multiple")):
        for m in pattern.finditer(text):
            if m.start() > 0 and (text[m.start() - 1].isalnum() or text[m.start() - 1] == "."):
                continue
            for g in (1, 2):
                if m.group(g) and free(m.span(g)):
                    found.append((m.group(g), kind))
                    taken.append(m.span(g))
    for m in _NUMBER_IN_PROSE.finditer(text):
        if free(m.span()) and not any(a <= m.start() < b for a, b in taken):
            found.append((m.group(0), "decimal"))
    return found


def _code_numbers(source: str) -> list[str]:
    """Numbers written in a code cell: its number literals and the numbers inside its strings."""
    out = []
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(_python(source)).readline))
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return _NUMBER_ANYWHERE.findall(re.sub(r"#.*", "", source))
    for tok in tokens:
        if tok.type == tokenize.NUMBER:
            out.append(tok.string.replace("_", "").rstrip("jJ"))
        elif tok.type in (tokenize.STRING, getattr(tokenize, "FSTRING_MIDDLE", -1)):
            out += _NUMBER_ANYWHERE.findall(tok.string)
    return out


def _output_text(cell) -> str:
    parts = []
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream":
            parts.append(out.get("text", ""))
        data = out.get("data", {})
        for mime in ("text/plain", "text/html", "text/markdown", "text/latex"):
            value = data.get(mime)
            if value:
                parts.append(value if isinstance(value, str) else "".join(value))
    return "\n".join(parts)


def _values(texts) -> set[float]:
    values = set()
    for t in texts:
        try:
            value = abs(float(t.replace("−", "-")))
        except ValueError:
            continue
        if math.isfinite(value):
            values.add(value)
    return values


_PRINTED_PERCENT = re.compile(r"(\d*\.?\d+)\s*(?:%|per\s*cent\b|percent\b)")


def printed_numbers(code_sources: list[str], outputs: list[str]) -> dict[str, set[float]]:
    """What the chapter writes in code or prints: ``"any"`` number, and each ``"percent"``
    (a number its code or outputs follow with % or "per cent")."""
    texts = [n for s in code_sources for n in _code_numbers(s)]
    texts += [n for o in outputs for n in _NUMBER_ANYWHERE.findall(o.replace("−", "-"))]
    strings = [s for s in code_sources] + outputs
    percents = [m.group(1) for s in strings for m in _PRINTED_PERCENT.finditer(s)]
    return {"any": _values(texts), "percent": _values(percents)}


def _decimals(number: str) -> tuple[float, int, bool]:
    """(value, digits shown after the point of the mantissa, exponent form?)."""
    text = number.replace("−", "-").lower()
    mantissa, _, _ = text.partition("e")
    places = len(mantissa.partition(".")[2])
    return float(text), places, "e" in text


def backed(number: str, kind: str, printed: dict[str, set[float]]) -> bool:
    """Whether ``number`` (as the prose writes it) is printed, as it is or rounded to the digits
    it shows; a percentage must be printed as a percentage."""
    value, places, exponent = _decimals(number)
    for v in printed["percent" if kind == "percent" else "any"]:
        if exponent:
            if value == 0:
                continue
            scale = 10 ** math.floor(math.log10(value))
            if math.isclose(round(v / scale, places), round(value / scale, places),
                            rel_tol=1e-9, abs_tol=0.0):
                return True
        elif round(v, places) == round(value, places) and (v != 0 or value == 0):
            return True
    return False


def unprinted(chapter: Path) -> dict[str, str]:
    """The numbers the chapter's prose leaves unprinted on purpose: number -> why."""
    return {m.group(1): " ".join(m.group(2).split())
            for _, cell in read_cells(chapter) if cell.cell_type == "markdown"
            for m in _UNPRINTED.finditer(cell.source)}


def prose_problems(chapter: Path, executed) -> list[Problem]:
    """Every number in the prose of ``chapter`` that its code and ``executed`` outputs lack.

    ``executed`` is the chapter's executed notebook (an ``nbformat`` node or a path).
    """
    import nbformat

    if not hasattr(executed, "cells"):
        executed = nbformat.read(executed, as_version=4)
    code = [c.source for c in executed.cells if c.cell_type == "code"]
    outputs = [_output_text(c) for c in executed.cells if c.cell_type == "code"]
    printed = printed_numbers(code, outputs)
    name = Path(chapter).name
    found = []
    allowed = unprinted(chapter)
    if len(allowed) > MAX_UNPRINTED:
        found.append(Problem(name, "unprinted", f"{len(allowed)} numbers left unprinted; at "
                                                f"most {MAX_UNPRINTED}"))
    for number, why in allowed.items():
        if len(why.split()) < 3:
            found.append(Problem(name, "unprinted", f"{number}: say why it is not printed"))
    for k, cell in read_cells(chapter):
        if cell.cell_type != "markdown":
            continue
        for number, kind in prose_numbers(cell.source):
            if number in allowed or backed(number, kind, printed):
                continue
            line = next((ln.strip() for ln in cell.source.splitlines() if number in ln), "")
            found.append(Problem(name, f"markdown cell {k}",
                                 f"{number} ({kind}) is not printed by the chapter: "
                                 f"{line[:110]}"))
    return found


# ------------------------------------------------------------------------ source notes
def _sections(chapter: Path):
    """(heading, text) of each top-level section (``## ...``) of the chapter's markdown."""
    heading, parts = "", []
    for _, cell in read_cells(chapter):
        if cell.cell_type != "markdown":
            continue
        for line in cell.source.splitlines():
            m = re.match(r"^##\s+(.*)", line)
            if m:
                yield heading, "\n".join(parts)
                heading, parts = m.group(1).strip(), []
            else:
                parts.append(line)
    yield heading, "\n".join(parts)


def notes_problems(chapter: Path) -> list[Problem]:
    """Where "OCR" is written outside the chapter's "Notes on the sources", or in an exercise."""
    name = Path(chapter).name
    found = []
    headings = []
    for heading, text in _sections(chapter):
        headings.append(heading)
        in_notes = heading.lower().startswith(NOTES_HEADING.lower())
        if re.search(r"\bOCR\b", heading) or (not in_notes and re.search(r"\bOCR\b", text)):
            line = next((ln.strip() for ln in text.splitlines() if "OCR" in ln), heading)
            found.append(Problem(name, f"section {heading!r}",
                                 f"'OCR' outside {NOTES_HEADING!r}: {line[:100]}"))
    for k, cell in read_cells(chapter):
        if cell.cell_type == "code" and re.search(r"\bOCR\b", cell.source):
            found.append(Problem(name, f"code cell {k}", "'OCR' in a code cell: the story of "
                                 f"the excerpt goes in {NOTES_HEADING!r}"))
        if cell.cell_type == "markdown":
            for block in re.finditer(r"(?ms)^(`{3,}|:{3,})\{exercise\}.*?^\1", cell.source):
                if "OCR" in block.group(0):
                    found.append(Problem(name, f"markdown cell {k}", "'OCR' in an exercise"))
    if not any(h.lower().startswith(NOTES_HEADING.lower()) for h in headings):
        found.append(Problem(name, "end", f"no section {NOTES_HEADING!r}"))
    return found


# ------------------------------------------------------------------------ command line
def executed_notebook(chapter: Path) -> Path:
    """The book build's executed notebook of ``chapter`` if newer than it, else a fresh one."""
    built = EXECUTED / f"{chapter.stem}.ipynb"
    if built.exists() and built.stat().st_mtime >= chapter.stat().st_mtime:
        return built
    from book.tooling import execute

    target = ROOT / "build" / "provenance" / f"{chapter.stem}.ipynb"
    target.parent.mkdir(parents=True, exist_ok=True)
    print(f"executing {chapter.name} ...", file=sys.stderr)
    execute(chapter, target)
    return target


def main(argv: list[str]) -> int:
    if not argv or argv[0] in ("-h", "--help") or len(argv) > 2:
        print(__doc__)
        return 2
    chapter = Path(argv[0]).resolve()
    executed = Path(argv[1]) if len(argv) == 2 else executed_notebook(chapter)
    sources = source_texts()
    if sources is None:
        print("source texts not given (set FLIGHTLIB_SOURCES to their folder): quotes not "
              "looked up",
              file=sys.stderr)
    problems = (check_problems(chapter, sources) + notes_problems(chapter)
                + prose_problems(chapter, executed))
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
