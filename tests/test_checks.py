"""Check cells: a failed check raises; each kind carries what backs it; recording is opt-in."""

import json

import numpy as np
import pytest

from flightlib import checks

QUOTE = "the damping ratio, although positive, is very small (0.0489)"


def test_check_passes_records_and_fails(tmp_path, monkeypatch):
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path))
    check = checks.for_chapter("99-test")
    result = check("a number", computed=0.04893, expected=0.0489, kind="source", quote=QUOTE,
                   reference="sec. 3.2.1", rtol=1e-3)
    assert result.passed and result.kind == "source" and result.reference == "sec. 3.2.1"
    assert result.quote == QUOTE
    with pytest.raises(AssertionError, match=r"eq. \(2\): computed 0.2, source gives 0.25"):
        check("eq. (2)", computed=0.2, expected=0.25, kind="source", quote="it is .25 here",
              reference="Table 2", rtol=1e-3)
    with pytest.raises(AssertionError, match=r"restored value is 0.25 \(ln 2"):
        check("restored", computed=0.2, expected=0.25, kind="reconstruction",
              reference="ln 2, lost in the excerpt", rtol=1e-3)
    with pytest.raises(AssertionError, match=r"independent route gives 0.25 \(simulation"):
        check("variance", computed=0.2, expected=0.25, kind="cross-check", route="simulation",
              rtol=1e-3)
    data = json.loads((tmp_path / "99-test.json").read_text())
    rows = data["checks"]
    assert data["chapter"] == "99-test"
    assert [r["passed"] for r in rows] == [True, False, False, False]
    assert [r["kind"] for r in rows] == ["source", "source", "reconstruction", "cross-check"]
    assert [r["quote"] for r in rows] == [QUOTE, "it is .25 here", None, None]
    assert rows[0]["expected"] == pytest.approx(0.0489)
    assert checks.read_ledger(tmp_path)[1]["label"] == "eq. (2)"
    assert not list(tmp_path.glob("*.part"))  # written whole, then renamed


def test_each_kind_needs_what_backs_it(tmp_path, monkeypatch):
    monkeypatch.delenv("FLIGHTLIB_LEDGER_DIR", raising=False)
    check = checks.for_chapter("96-test")
    with pytest.raises(TypeError, match="quote must be a non-empty string"):
        check("x", 1.0, 1.0, kind="source", reference="eq. (1)")
    with pytest.raises(TypeError, match="reference must be a non-empty string"):
        check("x", 1.0, 1.0, kind="source", quote="1.0")
    with pytest.raises(TypeError, match="route must be"):
        check("x", 1.0, 1.0, kind="cross-check", route="  ")
    with pytest.raises(TypeError, match="route is not for kind='source'"):
        check("x", 1.0, 1.0, kind="source", quote="1.0", reference="eq. (1)", route="sim")
    with pytest.raises(TypeError, match="quote is not for kind='reconstruction'"):
        check("x", 1.0, 1.0, kind="reconstruction", reference="memory", quote="1.0")
    with pytest.raises(TypeError, match="reference is not for kind='cross-check'"):
        check("x", 1.0, 1.0, kind="cross-check", reference="eq. (1)", route="simulation")
    with pytest.raises(TypeError, match="unexpected keyword argument 'ref'"):
        check("x", 1.0, 1.0, kind="source", ref="eq. (1)")
    with pytest.raises(ValueError, match="kind must be one of"):
        check("x", 1.0, 1.0, kind="identity", reference="eq. (1)")


def test_a_source_check_quotes_its_number(monkeypatch):
    monkeypatch.delenv("FLIGHTLIB_LEDGER_DIR", raising=False)
    check = checks.for_chapter("94-test")
    with pytest.raises(ValueError, match=r"\[0.693\] is not written in quote"):
        check("t_half |n|", 0.6931, 0.693, kind="source", quote="the time to half amplitude",
              reference="(3.3,25)", rtol=1e-3)
    assert check("root", -0.373 + 0.889j, -0.373 + 0.889j, kind="source",
                 quote="A3, Aa = - 0.373 + j0.889", reference="McLean (3.10)").passed
    assert check("pair", [0.25, 7.0], [0.25, 7], kind="source", quote="a = .25 and b = 7",
                 reference="Table 1").passed
    with pytest.raises(ValueError, match="at most 30 words"):
        check("long", 1.0, 1.0, kind="source", quote=" ".join(["word"] * 30 + ["1.0"]),
              reference="p. 1")
    assert checks.quote_numbers("(0.0489) and .067 rad s~'") == [0.0489, 0.067]


def test_recording_is_opt_in(tmp_path, monkeypatch):
    monkeypatch.delenv("FLIGHTLIB_LEDGER_DIR", raising=False)
    monkeypatch.chdir(tmp_path)
    assert checks.ledger_dir() is None
    checks.for_chapter("93-test")("x", 1.0, 1.0, kind="cross-check", route="closed form")
    assert not list(tmp_path.rglob("*.json"))
    with pytest.raises(ValueError, match="FLIGHTLIB_LEDGER_DIR"):
        checks.for_chapter("93-test", record=True)
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path / "ledger"))
    checks.for_chapter("93-test", record=False)("x", 1.0, 1.0, kind="cross-check", route="r")
    assert not (tmp_path / "ledger").exists()


def test_the_ledger_names_the_code_it_came_from(tmp_path, monkeypatch):
    chapter = tmp_path / "92-test.md"
    chapter.write_text("---\njupytext:\n  text_representation:\n    format_name: myst\n"
                       "kernelspec:\n  name: python3\n  display_name: Python 3\n---\n\n"
                       "Text.\n\n```{code-cell} ipython3\nx = 1\n```\n")
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path / "ledger"))
    monkeypatch.chdir(tmp_path)
    checks.for_chapter("92-test")
    first = json.loads((tmp_path / "ledger" / "92-test.json").read_text())["fingerprint"]
    assert first == checks.code_fingerprint(chapter)
    chapter.write_text(chapter.read_text().replace("Text.", "Other text."))
    assert checks.code_fingerprint(chapter) == first  # the prose is not executed
    chapter.write_text(chapter.read_text().replace("x = 1", "x = 2"))
    assert checks.code_fingerprint(chapter) != first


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
    assert json.loads((tmp_path / "97-test.json").read_text())["checks"] == []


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
    rows = json.loads((tmp_path / "95-test.json").read_text())["checks"]
    assert [(r["rtol"], r["atol"]) for r in rows] == [(0.0, 1e-12), (0.0, 1e-12), (0.0, 0.0),
                                                      (0.0, 0.0)]
