"""flightlib.tables: the HTML a notebook shows and the text nbval compares."""

import pytest

from flightlib.tables import Table


def test_html_and_text_hold_every_cell_escaped():
    t = Table([["phugoid", "0.0489"], ["short <period>", "0.387"]], ["mode", "ζ"],
              caption="McLean's DELTA, FC4")
    html = t._repr_html_()
    assert html.startswith('<div class="flightlib-table" tabindex="0"><table>'
                           '<caption>McLean&#x27;s DELTA')
    assert html.count("<tr>") == 3 and "short &lt;period&gt;" in html
    assert repr(t).splitlines() == ["McLean's DELTA, FC4", "mode            ζ",
                                    "phugoid         0.0489", "short <period>  0.387"]


def test_a_row_of_the_wrong_length_is_refused():
    with pytest.raises(ValueError, match=r"rows\[1\] must have 2 cells"):
        Table([["a", "b"], ["c"]], ["x", "y"])
