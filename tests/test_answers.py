"""flightlib.answers: a solution records its result, a student's value is checked against it."""

from __future__ import annotations

import json

import pytest

from flightlib.answers import check_answer, load_answers
from flightlib.checks import for_chapter, read_answers


@pytest.fixture
def recorded(tmp_path, monkeypatch, capsys):
    """Chapter 2's checker records two answers in a ledger folder; their table."""
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = for_chapter("02-random-processes")
    check.answer("2.1", 1.23456789, figures=3, reason="three significant figures")
    check.answer("2.2", 1.23456789, rtol=0.005, reason="a standard error of 0.5 %")
    check.answer("2.3b", -40.0, atol=0.5, reason="to the nearest degree")
    printed = capsys.readouterr().out
    return read_answers(tmp_path), printed


def test_the_solution_prints_what_it_records(recorded):
    table, printed = recorded
    assert printed.splitlines() == ["Answer to exercise 2.1: 1.23457",
                                    "Answer to exercise 2.2: 1.23457",
                                    "Answer to exercise 2.3b: -40"]
    assert table["2.1"]["value"] == 1.23456789 and table["2.1"]["printed"] == "1.23457"
    assert table["2.1"]["chapter"] == "02-random-processes"


def test_verdicts_right_high_low_and_unanswered(recorded):
    table, _ = recorded
    # three figures: half a unit of the third figure, 1.23 +- 0.005
    assert table["2.1"]["atol"] == pytest.approx(0.005) and table["2.1"]["rtol"] == 0.0
    assert check_answer("2.1", 1.23, answers=table).right
    assert check_answer("2.1", 1.239, answers=table).right
    assert check_answer("2.1", 1.24, answers=table).verdict == "too high"
    assert check_answer("2.1", 1.229, answers=table).verdict == "too low"
    assert repr(check_answer("2.1", 1.2346, answers=table)) == \
        "Exercise 2.1: right (to 3 significant figures)"
    assert repr(check_answer("2.2", 1.2346, answers=table)) == \
        "Exercise 2.2: right (within 0.5 %)"
    assert check_answer("2.1", 1.1 * 1.23456789, answers=table).verdict == "too high"
    assert check_answer("2.1", 0.9 * 1.23456789, answers=table).verdict == "too low"
    assert check_answer("2.3b", -40.4, answers=table).right
    assert check_answer("2.3b", -41.0, answers=table).verdict == "too low"
    assert repr(check_answer("2.1", None, answers=table)).endswith("no answer yet "
                                                                   "(give your value as a number)")
    # the verdict does not give the value away
    assert "1.23" not in repr(check_answer("2.1", 2.0, answers=table))


def test_answers_file_from_the_environment(recorded, tmp_path, monkeypatch):
    table, _ = recorded
    path = tmp_path / "handouts" / "answers.json"
    path.parent.mkdir()
    path.write_text(json.dumps({"answers": table}))
    monkeypatch.setenv("FLIGHTLIB_ANSWERS", str(path))
    assert load_answers() == table
    assert check_answer("2.1", 1.235).right
    monkeypatch.setenv("FLIGHTLIB_ANSWERS", str(tmp_path / "none.json"))
    with pytest.raises(FileNotFoundError, match="make student"):
        check_answer("2.1", 1.235)


@pytest.mark.parametrize("exercise, value, error, match", [
    ("2", 1.0, ValueError, "exercise must be an exercise number"),
    (2.1, 1.0, ValueError, "exercise must be"),
    ("9.9", 1.0, ValueError, "no recorded answer"),
    ("2.1", "1.2", TypeError, "value must be a real number"),
    ("2.1", float("nan"), ValueError, "value must be finite"),
])
def test_bad_input_names_the_argument(recorded, exercise, value, error, match):
    table, _ = recorded
    with pytest.raises(error, match=match):
        check_answer(exercise, value, answers=table)


def test_an_answer_needs_a_tolerance_and_its_own_chapter(tmp_path, monkeypatch):
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = for_chapter("02-random-processes")
    with pytest.raises(ValueError, match="give figures, rtol or atol"):
        check.answer("2.1", 1.0, reason="r")
    with pytest.raises(ValueError, match="not both"):
        check.answer("2.1", 1.0, figures=3, rtol=0.01, reason="r")
    with pytest.raises(ValueError, match="value 0 has no significant figures"):
        check.answer("2.1", 0.0, figures=3, reason="r")
    with pytest.raises(TypeError, match="figures"):
        check.answer("2.1", 1.0, figures=2.5, reason="r")
    with pytest.raises(ValueError, match="not an exercise of chapter"):
        check.answer("3.1", 1.0, rtol=0.01, reason="r")
    with pytest.raises(TypeError, match="reason"):
        check.answer("2.1", 1.0, rtol=0.01, reason=" ")
