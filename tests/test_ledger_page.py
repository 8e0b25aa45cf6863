"""The ledger page's extension: every row whole, and only ledgers of the current code."""

import json
import sys

import pytest
from sphinx.errors import ExtensionError

from flightlib.checks import code_fingerprint
from tests.helpers import ROOT

sys.path.insert(0, str(ROOT / "book" / "_ext"))
import flightlib_ledger as ledger  # noqa: E402

CHAPTER = ("---\njupytext:\n  text_representation:\n    format_name: myst\nkernelspec:\n"
           "  name: python3\n  display_name: Python 3\n---\n\n"
           "```{code-cell} ipython3\nx = 1\n```\n")


def _write(folder, stem, fingerprint, rows=()):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{stem}.json").write_text(json.dumps({"chapter": stem, "fingerprint": fingerprint,
                                                     "checks": list(rows)}))


def test_a_missing_or_stale_ledger_fails_the_build_and_names_the_chapter(tmp_path):
    (tmp_path / "chapters").mkdir()
    (tmp_path / "chapters" / "01-a.md").write_text(CHAPTER)
    folder = tmp_path / "ledger"
    with pytest.raises(ExtensionError, match="no record of chapters/01-a"):
        ledger.chapter_ledgers(folder, ["chapters/01-a"], tmp_path)
    _write(folder, "01-a", "0" * 64)
    with pytest.raises(ExtensionError, match="ledger of chapters/01-a .* other code"):
        ledger.chapter_ledgers(folder, ["chapters/01-a"], tmp_path)
    _write(folder, "01-a", code_fingerprint(tmp_path / "chapters" / "01-a.md"), [{"label": "x"}])
    assert ledger.chapter_ledgers(folder, ["chapters/01-a"], tmp_path) == {
        "chapters/01-a": [{"label": "x"}]}


def test_cells_keep_their_pipes_and_arrays_their_tolerance():
    assert ledger._cell("a | b\nc") == "a \\| b c"
    assert ledger._short({"size": 9, "min": 0.5, "max": 2.0, "complex": True}) == \
        "9 magnitudes in [0.5, 2]"
    row = {"kind": "source", "reference": "Table 1", "quote": "a | b is 0.25"}
    assert ledger._backing(row) == "Table 1: “a \\| b is 0.25”"
