"""Check cells: compare a computed number with the source's printed number or with an
independent route, and record the comparison for the book's reproduction ledger.

A chapter makes its checker once, ``check = for_chapter("04-modes")``. Every recorded check has
a *kind*:

``"source"``
    ``expected`` is a number the source prints, typed as the source prints it (a literal, so a
    reader can find it), and ``ref`` says where: the equation, table or figure.
``"cross-check"``
    ``expected`` comes from an independent route (another method, a simulation, a closed
    form), and ``route`` says which.

>>> check = for_chapter("doc-example", record=False)
>>> check("static deflection 1/omega_n^2", computed=1 / 9.0, expected=0.1111,
...       kind="source", ref="Etkin eq. (2.5,5)", rtol=1e-3)
✓ source check passed: static deflection 1/omega_n^2
>>> check("mean square of the filter output", computed=0.5, expected=0.5 + 1e-12,
...       kind="cross-check", route="Lyapunov equation against the spectrum integral",
...       rtol=1e-10)                     # the quadrature's error estimate
✓ cross-check passed: mean square of the filter output

A failed check raises ``AssertionError`` with both numbers, so nbval (and the book build) fail.
Every check, passed or failed, is appended to ``build/ledger/<chapter>.json`` in the checkout;
the book's reproduction ledger is made from those files. A demonstration of an identity (a
quantity compared with itself, or with a formula equal to it by construction) is not a check:
print it, do not record it.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ._validation import as_choice, as_flag, as_scalar

__all__ = ["KINDS", "Check", "for_chapter", "ledger_dir", "read_ledger"]

#: The kinds of recorded check: a number printed in the source, or two independent routes.
KINDS = ("source", "cross-check")


@dataclass(frozen=True)
class Check:
    """One recorded comparison of a computed value with the source's value."""

    chapter: str
    label: str
    computed: object
    expected: object
    rtol: float
    atol: float
    passed: bool
    kind: str
    reference: str  # where the source prints ``expected`` (source) or the route (cross-check)

    def __repr__(self) -> str:  # short, so a check cell's echo does not flood the page
        what = "source check" if self.kind == "source" else "cross-check"
        return f"{'✓' if self.passed else '✗'} {what} {'passed' if self.passed else 'FAILED'}: " \
               f"{self.label}"


def ledger_dir() -> Path:
    """Folder of the per-chapter ledger files (``$FLIGHTLIB_LEDGER_DIR`` or ``build/ledger``)."""
    env = os.environ.get("FLIGHTLIB_LEDGER_DIR")
    if env:
        return Path(env)
    return Path(__file__).resolve().parent.parent / "build" / "ledger"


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


def for_chapter(chapter: str, *, record: bool = True):
    """Return ``check(label, computed, expected, *, kind, ref or route, rtol, atol)``.

    Parameters
    ----------
    chapter : str
        The chapter's file stem, e.g. ``"01-transforms"``.
    record : bool
        Write each check to the chapter's ledger file (default True). The file is started
        afresh when this function is called, so re-running a chapter replaces its entries.
    """
    if not isinstance(chapter, str) or not chapter:
        raise TypeError(f"chapter must be a non-empty string, got {chapter!r}")
    record = as_flag(record, "record")
    path = ledger_dir() / f"{chapter}.json"
    entries: list[dict] = []
    if record:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("[]")

    def check(label: str, computed, expected, *, kind: str, ref: str | None = None,
              route: str | None = None, rtol: float | None = None,
              atol: float | None = None) -> Check:
        """Assert ``computed`` is close to ``expected`` (numpy ``isclose`` semantics, all
        elements) and record the comparison.

        ``label`` says what is compared; ``kind`` is ``"source"`` (then ``ref`` names the
        equation, table or figure that prints ``expected``) or ``"cross-check"`` (then
        ``route`` names the independent computation that gave ``expected``). State the reason
        for ``rtol``/``atol`` (the printed rounding, an error estimate, a standard error) beside
        the call. A tolerance not given is zero: with neither, the values must be equal (a
        count, a sympy result), and ``atol`` alone is an absolute bound only, never widened
        by a relative one the caller did not state.
        """
        if not isinstance(label, str) or not label:
            raise TypeError(f"label must be a non-empty string, got {label!r}")
        if as_choice(kind, "kind", KINDS) == "source":
            kind = "source"
            if route is not None:
                raise TypeError("route is for kind='cross-check'; a source check takes ref")
            if not isinstance(ref, str) or not ref.strip():
                raise TypeError(f"ref must name the equation, table or figure that prints the "
                                f"expected value, got {ref!r}")
            reference = ref.strip()
        else:
            kind = "cross-check"
            if ref is not None:
                raise TypeError("ref is for kind='source'; a cross-check takes route")
            if not isinstance(route, str) or not route.strip():
                raise TypeError(f"route must name the independent computation, got {route!r}")
            reference = route.strip()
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
                       kind, reference)
        if record:
            try:
                deviation = float(np.max(np.abs(np.asarray(computed) - np.asarray(expected))))
            except (TypeError, ValueError):
                deviation = None
            entries.append({**asdict(result), "computed": _plain(computed),
                            "expected": _plain(expected), "deviation": deviation})
            path.write_text(json.dumps(entries, indent=1))
        if not passed:
            other = "source gives" if kind == "source" else "independent route gives"
            raise AssertionError(f"{label}: computed {computed!r}, {other} {expected!r} "
                                 f"({reference}; rtol={rtol}, atol={atol})")
        return result

    return check


def read_ledger(folder: Path | None = None) -> list[dict]:
    """All recorded checks, chapter by chapter (sorted by file name)."""
    if folder is None:
        folder = ledger_dir()
    elif not isinstance(folder, (str, os.PathLike)):
        raise TypeError(f"folder must be a path (str or os.PathLike), got "
                        f"{type(folder).__name__}")
    elif not Path(folder).is_dir():
        raise ValueError(f"folder must be an existing directory, got {str(folder)!r}")
    folder = Path(folder)
    rows: list[dict] = []
    for path in sorted(folder.glob("*.json")):
        rows.extend(json.loads(path.read_text()))
    return rows
