"""Answers a student can check without seeing the solution.

A chapter's solution cell gives the exercise's result to its checker's ``answer`` (see
`flightlib.checks.for_chapter`)::

    check.answer("2.1", sigma_w, figures=3, reason="the exercise asks for three figures")

which prints the value and, in the book build, records it with its tolerance in the chapter's
ledger file. ``make student`` gathers the recorded answers into ``answers.json`` beside the
handouts, where a student's call finds them::

    check_answer("2.1", my_sigma_w)     # Exercise 2.1: right (to 3 significant figures)

The verdict is "right" within the recorded tolerance, and otherwise only "too high" or "too
low": it does not give the value away.
"""

from __future__ import annotations

import json
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["EXERCISE", "ANSWERS_FILE", "Verdict", "check_answer", "load_answers",
           "answer_text", "tolerance_text"]

#: An exercise as the book numbers it: chapter, a dot, the exercise's number in the chapter,
#: and an optional part letter ("2.1", "4.3b").
EXERCISE = re.compile(r"(?P<chapter>[1-9]\d*)\.(?P<number>[1-9]\d*)(?P<part>[a-z]?)")
#: The file of the answers beside the handouts (``make student`` writes it).
ANSWERS_FILE = "answers.json"


def exercise_id(exercise) -> str:
    """``exercise`` checked against `EXERCISE`, or ``ValueError`` naming the argument."""
    if not isinstance(exercise, str) or not EXERCISE.fullmatch(exercise.strip()):
        raise ValueError(f"exercise must be an exercise number as the book prints it, such as "
                         f"'2.1' or '4.3b', got {exercise!r}")
    return exercise.strip()


def answer_text(value: float) -> str:
    """How a solution prints an answer: six significant figures."""
    from ._validation import as_scalar

    return f"{as_scalar(value, 'value'):.6g}"


@dataclass(frozen=True)
class Verdict:
    """The result of `check_answer`: ``verdict`` is "right", "too high", "too low" or
    "no answer"; ``right`` is True only for "right"."""

    exercise: str
    verdict: str
    tolerance: str

    @property
    def right(self) -> bool:
        return self.verdict == "right"

    def __repr__(self) -> str:
        if self.verdict == "right":
            return f"Exercise {self.exercise}: right ({self.tolerance})"
        if self.verdict == "no answer":
            return f"Exercise {self.exercise}: no answer yet (give your value as a number)"
        return f"Exercise {self.exercise}: {self.verdict} (not within {self.tolerance})"

    __str__ = __repr__


def tolerance_text(rtol: float, atol: float, figures: int | None = None) -> str:
    """How a verdict states an answer's tolerance: "to 3 significant figures", "within 0.5 %"."""
    from ._validation import as_int, as_scalar

    rtol = as_scalar(rtol, "rtol", nonnegative=True)
    atol = as_scalar(atol, "atol", nonnegative=True)
    figures = None if figures is None else as_int(figures, "figures", low=1, high=15)
    if figures:
        return f"to {figures} significant figure{'s' if figures > 1 else ''}"
    parts = []
    if rtol:
        parts.append(f"{100 * rtol:.3g} %")
    if atol:
        parts.append(f"{atol:.3g}")
    return "within " + " or ".join(parts) if parts else "exactly"


def load_answers(path=None) -> dict:
    """The recorded answers: from ``path``, else ``$FLIGHTLIB_ANSWERS``, else
    ``answers.json`` in the working directory (where a handout runs)."""
    if path is None:
        path = os.environ.get("FLIGHTLIB_ANSWERS", "").strip() or ANSWERS_FILE
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a path (str or os.PathLike), got {type(path).__name__}")
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no answers file at {str(path)!r}: it is written beside the "
                                f"handouts by `make student` (or set FLIGHTLIB_ANSWERS)")
    return json.loads(path.read_text())["answers"]


def check_answer(exercise: str, value, *, answers=None) -> Verdict:
    """Whether ``value`` is the answer to ``exercise`` within the exercise's tolerance.

    Parameters
    ----------
    exercise : str
        The exercise's number as the book prints it, e.g. ``"2.1"``.
    value : float or None
        The student's result, in the units the exercise asks for. None means "not answered".
    answers : dict, path or None
        The recorded answers (`load_answers` of it when a path or None).

    Returns
    -------
    Verdict
        Shown as "Exercise 2.1: right (to 3 significant figures)", or "too high"/"too low".
    """
    exercise = exercise_id(exercise)
    table = answers if isinstance(answers, dict) else load_answers(answers)
    if exercise not in table:
        raise ValueError(f"exercise {exercise!r} has no recorded answer; those with one: "
                         f"{', '.join(sorted(table, key=_order))}")
    entry = table[exercise]
    rtol, atol = float(entry["rtol"]), float(entry["atol"])
    tolerance = tolerance_text(rtol, atol, entry.get("figures"))
    if value is None:
        return Verdict(exercise, "no answer", tolerance)
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            and not (isinstance(value, np.ndarray) and value.size == 1):
        raise TypeError(f"value must be a real number, got {type(value).__name__} "
                        f"{value!r:.40}")
    value = float(np.asarray(value).ravel()[0])
    if not math.isfinite(value):
        raise ValueError(f"value must be finite, got {value}")
    expected = float(entry["value"])
    if math.isclose(value, expected, rel_tol=rtol, abs_tol=atol) or value == expected:
        return Verdict(exercise, "right", tolerance)
    return Verdict(exercise, "too high" if value > expected else "too low", tolerance)


def _order(exercise: str):
    m = EXERCISE.fullmatch(exercise)
    return (int(m["chapter"]), int(m["number"]), m["part"]) if m else (0, 0, exercise)
