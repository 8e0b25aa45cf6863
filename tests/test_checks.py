"""Check cells: a failed check raises, every check is recorded for the ledger with its kind."""

import json

import numpy as np
import pytest

from flightlib import checks


def test_check_passes_records_and_fails(tmp_path, monkeypatch):
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = checks.for_chapter("99-test")
    result = check("a number", computed=1 / 9, expected=0.1111, kind="source", ref="eq. (1)",
                   rtol=1e-3)
    assert result.passed and result.kind == "source" and result.reference == "eq. (1)"
    with pytest.raises(AssertionError, match=r"eq. \(2\): computed 0.2, source gives 0.25"):
        check("eq. (2)", computed=0.2, expected=0.25, kind="source", ref="Table 2", rtol=1e-3)
    with pytest.raises(AssertionError, match=r"independent route gives 0.25 \(simulation"):
        check("variance", computed=0.2, expected=0.25, kind="cross-check", route="simulation",
              rtol=1e-3)
    rows = json.loads((tmp_path / "99-test.json").read_text())
    assert [r["passed"] for r in rows] == [True, False, False]
    assert [r["kind"] for r in rows] == ["source", "source", "cross-check"]
    assert [r["reference"] for r in rows] == ["eq. (1)", "Table 2", "simulation"]
    assert rows[0]["expected"] == pytest.approx(0.1111)
    assert checks.read_ledger(tmp_path)[1]["label"] == "eq. (2)"


def test_kind_needs_its_reference(tmp_path, monkeypatch):
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = checks.for_chapter("96-test")
    with pytest.raises(TypeError, match="ref must name"):
        check("x", 1.0, 1.0, kind="source")
    with pytest.raises(TypeError, match="route must name"):
        check("x", 1.0, 1.0, kind="cross-check", route="  ")
    with pytest.raises(TypeError, match="route is for kind='cross-check'"):
        check("x", 1.0, 1.0, kind="source", ref="eq. (1)", route="simulation")
    with pytest.raises(TypeError, match="ref is for kind='source'"):
        check("x", 1.0, 1.0, kind="cross-check", ref="eq. (1)", route="simulation")
    with pytest.raises(ValueError, match="kind must be one of"):
        check("x", 1.0, 1.0, kind="identity", ref="eq. (1)")


def test_check_arrays_complex_and_flags(tmp_path, monkeypatch):
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = checks.for_chapter("98-test")
    cross = {"kind": "cross-check", "route": "another method"}
    check("array", np.array([1.0, 2.0]), [1.0, 2.0 + 1e-12], **cross, rtol=1e-11)
    check("complex", -0.0033 + 0.0672j, -0.0033 + 0.0672j, **cross)
    check("flag", True, True, **cross)
    with pytest.raises(AssertionError):
        check("flag", "refused", None, **cross)
    with pytest.raises(ValueError, match="shape"):
        check("shapes", np.ones(3), np.ones(2), **cross)
    with pytest.raises(TypeError, match="label"):
        check("", 1.0, 1.0, **cross)
    rows = checks.read_ledger(tmp_path)
    assert rows[1]["computed"] == [-0.0033, 0.0672]


def test_rerun_starts_afresh(tmp_path, monkeypatch):
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    checks.for_chapter("97-test")("x", 1.0, 1.0, kind="cross-check", route="closed form")
    checks.for_chapter("97-test")
    assert json.loads((tmp_path / "97-test.json").read_text()) == []


def test_a_tolerance_not_given_is_zero(tmp_path, monkeypatch):
    # atol alone bounds the absolute difference only (numpy's isclose would add its default
    # rtol, 1e-5 times |expected|); with no tolerance at all the values must be equal
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = checks.for_chapter("95-test")
    assert check("atol", 100.0 + 9e-13, 100.0, kind="cross-check", route="r", atol=1e-12).passed
    with pytest.raises(AssertionError, match="atol=1e-12"):
        check("atol only", 100.0 + 1e-8, 100.0, kind="cross-check", route="r", atol=1e-12)
    assert check("count", 3, 3, kind="cross-check", route="r").passed
    with pytest.raises(AssertionError, match="rtol=0.0, atol=0.0"):
        check("exact", 1.0 + 1e-15, 1.0, kind="cross-check", route="r")
    rows = json.loads((tmp_path / "95-test.json").read_text())
    assert [(r["rtol"], r["atol"]) for r in rows] == [(0.0, 1e-12), (0.0, 1e-12), (0.0, 0.0),
                                                      (0.0, 0.0)]
