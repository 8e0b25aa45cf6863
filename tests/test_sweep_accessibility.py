"""The explorers' static sweeps carry a text alternative and a labelled slider (no browser).

The browser-side behaviour (the alternative follows the frame) is checked by
tests/test_accessibility.py on the built book.
"""

import re

import pytest

from flightlib.explorers import all_explorers
from flightlib.explorers._base import MIN_FRAMES

CLASSES = all_explorers()


@pytest.fixture(scope="module", params=CLASSES, ids=lambda c: c.__name__)
def sweep_html(request):
    explorer = request.param()
    first = next(c for c in explorer.controls if c.kind != "choice")
    return first, explorer.sweep(first.name, first.grid(MIN_FRAMES)).data


def test_frame_image_has_a_text_alternative(sweep_html):
    control, html = sweep_html
    alt = re.search(r'<img id="_anim_img[0-9a-f]+" alt="([^"]*)"', html)
    assert alt, "the sweep's frame image has no alt attribute"
    text = alt.group(1)
    assert len(text) > 40 and "Explorer figure" in text and f"frame 1 of {MIN_FRAMES}" in text
    assert not re.search(r"\.(png|jpe?g|svg)\b", text), text
    assert "$" not in text and "\\" not in text, f"mathtext left in the alt text: {text}"


def test_slider_has_a_label_and_a_value_text(sweep_html):
    control, html = sweep_html
    slider = re.search(r'<input id="_anim_slider[0-9a-f]+"[^>]*>', html).group(0)
    assert f'aria-label="{control.label}"' in slider
    assert 'aria-valuetext="' in slider


def test_the_slider_shows_its_setting(sweep_html):
    control, html = sweep_html
    slider = re.search(r'<input id="(_anim_slider[0-9a-f]+)"[^>]*>', html)
    shown = re.search(r'<output id="(_flightlib_value_[0-9a-f]+)" class="flightlib-sweep-value" '
                      r'for="(\w+)">([^<]*)</output>', html[slider.end():])
    assert shown and shown.group(2) == slider.group(1), "no output beside the slider"
    assert shown.group(3).startswith(f"{control.label} = ")
    assert f"document.getElementById({shown.group(1)!r})".replace("'", '"') in html
    assert "value.textContent = settings[k]" in html


def test_explicit_alt_is_used_and_checked():
    explorer = CLASSES[0]()
    first = next(c for c in explorer.controls if c.kind != "choice")
    html = explorer.sweep(first.name, first.grid(MIN_FRAMES), alt="Frames of a test figure").data
    assert 'alt="Frames of a test figure (shown at' in html
    with pytest.raises(TypeError, match="alt"):
        explorer.sweep(first.name, first.grid(MIN_FRAMES), alt="  ")
