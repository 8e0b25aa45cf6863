"""Check cells: compare a computed number with a number the source prints, with a value the
chapter restored, or with an independent route, and record the comparison for the ledger.

A chapter makes its checker once, ``check = for_chapter("04-modes")``. Every recorded check has
a *kind*, and each kind carries what backs it:

``"source"``
    ``expected`` is a number the source prints as a result, typed as the source prints it (a
    literal, so a reader can find it); ``quote`` is the short passage of the source that holds
    it, word for word as the excerpt reads (its misprints included), and ``reference`` is the
    equation, table, figure or page as the source numbers them.
``"reconstruction"``
    ``expected`` is a value the chapter restored where the excerpt lost it, or typed from
    another reference; ``reference`` says which, and how sure the reading is.
``"cross-check"``
    ``expected`` comes from an independent route (another method, a simulation, a closed
    form), and ``route`` says which.

A definition, a limit, an identity or another vehicle's data is none of these: print it as a
demonstration, do not record it.

>>> check = for_chapter("doc-example", record=False)
>>> check("phugoid damping ratio", computed=0.04893, expected=0.0489, kind="source",
...       quote="the damping ratio, although positive, is very small (0.0489)",
...       reference="McLean sec. 3.2.1", rtol=0.5e-4 / 0.0489)  # printed to 3 figures
✓ source check passed: phugoid damping ratio
>>> check("mean square of the filter output", computed=0.5, expected=0.5 + 1e-12,
...       kind="cross-check", route="Lyapunov equation against the spectrum integral",
...       rtol=1e-10)                     # the quadrature's error estimate
✓ cross-check passed: mean square of the filter output

A failed check raises ``AssertionError`` with both numbers, so nbval (and the book build) fail.
Recording is opt-in: only when ``$FLIGHTLIB_LEDGER_DIR`` names a folder (the book build sets
it) is each check appended to ``<folder>/<chapter>.json``, from which the book's reproduction
ledger is made. A chapter run in JupyterLab, or a reader's own script, writes nothing.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ._validation import as_choice, as_flag, as_int, as_scalar

__all__ = ["KINDS", "QUOTE_WORDS", "Check", "code_fingerprint", "for_chapter", "ledger_dir",
           "quote_numbers", "read_answers", "read_ledger"]

#: The kinds of recorded check: a number the source prints, a value the chapter restored, and
#: two independent routes.
KINDS = ("source", "reconstruction", "cross-check")
#: The most words a source check's quote may have: enough for the sentence or table row that
#: holds the number, short enough to find in the source at a glance.
QUOTE_WORDS = 30
#: What each kind's ``reference`` argument is called at the call.
_REFERENCE_ARG = {"source": "reference", "reconstruction": "reference", "cross-check": "route"}
_NUMBER = re.compile(r"\d*\.\d+|\d+")
_WHAT = {"source": "source check", "reconstruction": "reconstruction check",
         "cross-check": "cross-check"}


@dataclass(frozen=True)
class Check:
    """One recorded comparison of a computed value with an expected one."""

    chapter: str
    label: str
    computed: object
    expected: object
    rtol: float
    atol: float
    passed: bool
    kind: str
    reference: str  # the source's equation/table/page, the restored value's reference, or the route
    quote: str | None = None  # source checks: the passage of the source that prints ``expected``

    def __repr__(self) -> str:  # short, so a check cell's echo does not flood the page
        return f"{'✓' if self.passed else '✗'} {_WHAT[self.kind]} " \
               f"{'passed' if self.passed else 'FAILED'}: {self.label}"


def ledger_dir() -> Path | None:
    """Folder of the per-chapter ledger files: ``$FLIGHTLIB_LEDGER_DIR``, or None (no ledger)."""
    env = os.environ.get("FLIGHTLIB_LEDGER_DIR", "").strip()
    return Path(env) if env else None


def code_fingerprint(chapter: Path) -> str:
    """SHA-256 of a MyST chapter's code cells, in order: what its execution depends on.

    The book's execution cache keys on the code cells too, so a ledger with the chapter's
    current fingerprint came from an execution of the chapter's current code.
    """
    import hashlib

    import jupytext

    nb = jupytext.read(Path(chapter), fmt="md:myst")
    code = "\n\0".join(cell.source for cell in nb.cells if cell.cell_type == "code")
    return hashlib.sha256(code.encode()).hexdigest()


def quote_numbers(quote: str) -> list[float]:
    """The unsigned numbers written in ``quote`` (``.0489`` reads as 0.0489)."""
    return [float(m) for m in _NUMBER.findall(_text(quote, "quote"))]


def _parts(value) -> list[float]:
    """The magnitudes a printed number shows: of each element, of the real and imaginary parts."""
    arr = np.asarray(value)
    if arr.dtype.kind == "c":
        arr = np.concatenate([arr.real.ravel(), arr.imag.ravel()])
    return [abs(float(v)) for v in np.ravel(arr)]


def _plain(value):
    arr = np.asarray(value)
    if arr.size > 4 and arr.dtype.kind in "biufc":  # an array: its size and range
        mags = np.abs(arr) if arr.dtype.kind == "c" else arr
        return {"size": int(arr.size), "min": float(np.min(mags)), "max": float(np.max(mags)),
                "complex": arr.dtype.kind == "c"}
    if arr.dtype.kind == "c":
        return [[float(v.real), float(v.imag)] for v in arr.ravel()] if arr.ndim else \
            [float(arr.real), float(arr.imag)]
    if arr.dtype.kind in "biuf":
        return arr.tolist()
    return str(value)


def _text(value, name: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise TypeError(f"{name} must be a non-empty string, got {value!r}")
    return " ".join(value.split())


def for_chapter(chapter: str, *, record: bool | None = None):
    """Return ``check(label, computed, expected, *, kind, quote, reference, route, rtol, atol)``.

    Parameters
    ----------
    chapter : str
        The chapter's file stem, e.g. ``"01-transforms"``.
    record : bool or None
        Write each check to ``<ledger_dir()>/<chapter>.json``. None (the default) records when
        ``$FLIGHTLIB_LEDGER_DIR`` is set and not otherwise; True without it is an error. The
        file is started afresh when this function is called, so re-running a chapter replaces
        its entries; it carries the :func:`code_fingerprint` of ``<chapter>.md`` when that file
        is in the working directory (where the book build executes a chapter).
    """
    if not isinstance(chapter, str) or not chapter:
        raise TypeError(f"chapter must be a non-empty string, got {chapter!r}")
    folder = ledger_dir()
    if record is None:
        record = folder is not None
    elif as_flag(record, "record") and folder is None:
        raise ValueError("record=True needs FLIGHTLIB_LEDGER_DIR, the folder of the ledger")
    path = folder / f"{chapter}.json" if record else None
    entries: list[dict] = []
    answers: dict[str, dict] = {}
    source = Path.cwd() / f"{chapter}.md"
    fingerprint = code_fingerprint(source) if record and source.is_file() else None

    def write():
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(".json.part")
        partial.write_text(json.dumps({"chapter": chapter, "fingerprint": fingerprint,
                                       "checks": entries, "answers": answers}, indent=1))
        partial.replace(path)  # a reader never sees a half-written file

    if record:
        write()

    def check(label: str, computed, expected, *, kind: str, quote: str | None = None,
              reference: str | None = None, route: str | None = None,
              rtol: float | None = None, atol: float | None = None) -> Check:
        """Assert ``computed`` is close to ``expected`` (numpy ``isclose`` semantics, all
        elements) and record the comparison.

        ``label`` says what is compared. ``kind="source"`` takes ``quote`` (the source's words
        that print ``expected``, at most :data:`QUOTE_WORDS` words; every number of
        ``expected`` must be written in it) and ``reference`` (its equation, table, figure or
        page); ``kind="reconstruction"`` takes ``reference`` (where the restored value comes
        from); ``kind="cross-check"`` takes ``route`` (the independent computation). State the
        reason for ``rtol``/``atol`` (the printed rounding, an error estimate, a standard
        error) beside the call. A tolerance not given is zero: with neither, the values must be
        equal (a count, a sympy result), and ``atol`` alone is an absolute bound only.
        """
        if not isinstance(label, str) or not label:
            raise TypeError(f"label must be a non-empty string, got {label!r}")
        kind = as_choice(kind, "kind", KINDS)
        given = {"quote": quote, "reference": reference, "route": route}
        wanted = {_REFERENCE_ARG[kind]} | ({"quote"} if kind == "source" else set())
        for name, value in given.items():
            if name not in wanted and value is not None:
                takes = " and ".join(sorted(wanted))
                raise TypeError(f"{name} is not for kind={kind!r}, which takes {takes}")
        for name in sorted(wanted):
            _text(given[name], name)
        ref_text = _text(given[_REFERENCE_ARG[kind]], _REFERENCE_ARG[kind])
        quote_text = None
        if kind == "source":
            quote_text = _text(quote, "quote")
            if len(quote_text.split()) > QUOTE_WORDS:
                raise ValueError(f"quote must be at most {QUOTE_WORDS} words, the passage that "
                                 f"holds the number; got {len(quote_text.split())}")
            printed = quote_numbers(quote_text)
            missing = [v for v in _parts(expected)
                       if not any(np.isclose(v, p, rtol=1e-12, atol=0.0) for p in printed)]
            if missing:
                raise ValueError(f"expected must be a number the quote prints; {missing} is "
                                 f"not written in quote {quote_text!r}")
        rtol = 0.0 if rtol is None else as_scalar(rtol, "rtol", nonnegative=True)
        atol = 0.0 if atol is None else as_scalar(atol, "atol", nonnegative=True)
        if isinstance(expected, (bool, str)) or isinstance(computed, (bool, str)):
            passed = computed == expected
        else:
            c = np.asarray(computed)
            e = np.asarray(expected)
            if c.shape != e.shape and e.size != 1:
                raise ValueError(f"computed has shape {c.shape} but expected has {e.shape}")
            passed = bool(np.all(np.isclose(c, e, rtol=rtol, atol=atol)))
        result = Check(chapter, label, computed, expected, float(rtol), float(atol), passed,
                       kind, ref_text, quote_text)
        if record:
            try:
                deviation = float(np.max(np.abs(np.asarray(computed) - np.asarray(expected))))
            except (TypeError, ValueError):
                deviation = None
            entries.append({**asdict(result), "computed": _plain(computed),
                            "expected": _plain(expected), "deviation": deviation})
            write()
        if not passed:
            other = {"source": "source gives", "reconstruction": "restored value is",
                     "cross-check": "independent route gives"}[kind]
            raise AssertionError(f"{label}: computed {computed!r}, {other} {expected!r} "
                                 f"({ref_text}; rtol={rtol}, atol={atol})")
        return result

    def answer(exercise: str, value, *, figures: int | None = None, rtol: float | None = None,
               atol: float | None = None, reason: str):
        """Print the result of ``exercise`` (its number as the book prints it, e.g. "2.1")
        and record it for `flightlib.answers.check_answer`, with the tolerance a student's
        value is held to and the reason for it.

        ``figures=3`` (the exercise asks for three significant figures) holds a student's
        value to half a unit of the third figure of ``value``: the rounding of a value given
        to three figures. Otherwise give ``rtol`` and/or ``atol`` (a Monte Carlo result's
        standard error, a reading off a graph) and say why in ``reason``.
        """
        import math

        from .answers import EXERCISE, answer_text, exercise_id

        exercise = exercise_id(exercise)
        prefix = chapter.split("-")[0]     # "02" of "02-random-processes"
        if prefix.isdigit() and int(prefix) != int(EXERCISE.fullmatch(exercise)["chapter"]):
            raise ValueError(f"exercise {exercise!r} is not an exercise of chapter {chapter!r}")
        value = as_scalar(value, "value")
        rtol_ = 0.0 if rtol is None else as_scalar(rtol, "rtol", nonnegative=True)
        atol_ = 0.0 if atol is None else as_scalar(atol, "atol", nonnegative=True)
        if figures is not None:
            figures = as_int(figures, "figures", low=1, high=15)
            if rtol_ or atol_:
                raise ValueError("give figures or rtol/atol, not both")
            if value == 0.0:
                raise ValueError("value 0 has no significant figures: give atol instead of "
                                 "figures")
            atol_ = 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - figures + 1)
        if rtol_ == 0.0 and atol_ == 0.0:
            raise ValueError("give figures, rtol or atol: the precision the exercise asks for")
        reason = _text(reason, "reason")
        if record:
            answers[exercise] = {"value": value, "rtol": rtol_, "atol": atol_,
                                 "figures": figures, "reason": reason,
                                 "printed": answer_text(value)}
            write()
        print(f"Answer to exercise {exercise}: {answer_text(value)}")
        return value

    check.answer = answer
    return check


def read_answers(folder: Path | None = None) -> dict[str, dict]:
    """Every chapter's recorded answers, ``{"2.1": {"value", "rtol", "atol", "reason",
    "printed", "chapter"}}``, from the ledger files of ``folder`` (default :func:`ledger_dir`)."""
    if folder is None:
        folder = ledger_dir()
        if folder is None:
            raise ValueError("folder not given and FLIGHTLIB_LEDGER_DIR not set")
    if not isinstance(folder, (str, os.PathLike)) or not Path(folder).is_dir():
        raise ValueError(f"folder must be an existing directory, got {folder!r}")
    out: dict[str, dict] = {}
    for path in sorted(Path(folder).glob("*.json")):
        data = json.loads(path.read_text())
        for exercise, entry in data.get("answers", {}).items():
            out[exercise] = {**entry, "chapter": data["chapter"]}
    return out


def read_ledger(folder: Path | None = None) -> list[dict]:
    """All recorded checks, chapter by chapter (sorted by file name); ``folder`` defaults to
    :func:`ledger_dir`."""
    if folder is None:
        folder = ledger_dir()
        if folder is None:
            raise ValueError("folder not given and FLIGHTLIB_LEDGER_DIR not set")
    elif not isinstance(folder, (str, os.PathLike)):
        raise TypeError(f"folder must be a path (str or os.PathLike), got "
                        f"{type(folder).__name__}")
    if not Path(folder).is_dir():
        raise ValueError(f"folder must be an existing directory, got {str(folder)!r}")
    folder = Path(folder)
    rows: list[dict] = []
    for path in sorted(folder.glob("*.json")):
        rows.extend(json.loads(path.read_text())["checks"])
    return rows
