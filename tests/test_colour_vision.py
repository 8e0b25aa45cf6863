"""The book's line colours stay apart for readers with colour-vision deficiency.

Each colour of ``flightlib.plotting.PALETTE`` is passed through the Machado, Oliveira &
Fernandes (2009) simulations of protanopia, deuteranopia and tritanopia (severity 1, the
3x3 matrices of their Table 1 applied to linear sRGB), and every pair must stay at least
``MIN_DELTA_E`` apart in CIEDE2000 (Sharma, Wu & Dalal 2005) in normal vision and in each
simulation. The colour difference is computed here and checked against published test pairs.

Why 10: CIEDE2000 is scaled so that a difference of about 1 is just noticeable between large
side-by-side patches; plot lines are thin marks, for which the noticeable difference grows
several-fold as the mark shrinks (Stone, Szafir & Setlur 2014, "An engineering model for colour
difference as a function of size"). 10 asks for a difference clear at line width, not merely
measurable. For comparison, matplotlib's default cycle fails it: its orange C1 and green C2
are 1.3 apart under protanopia (``test_default_cycle_is_not_safe`` records this).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from matplotlib.colors import to_rgb

from flightlib import plotting

#: See the module docstring for the reason of this threshold.
MIN_DELTA_E = 10.0

#: WCAG 2.1 success criterion 1.4.11 (non-text contrast): graphical objects needed to
#: understand the content have a contrast of at least 3:1 against adjacent colours.
MIN_CONTRAST = 3.0

#: Machado et al. (2009), Table 1, severity 1.0: linear-sRGB matrices.
MACHADO_2009 = {
    "protanopia": [[0.152286, 1.052583, -0.204868],
                   [0.114503, 0.786281, 0.099216],
                   [-0.003882, -0.048116, 1.051998]],
    "deuteranopia": [[0.367322, 0.860646, -0.227968],
                     [0.280085, 0.672501, 0.047413],
                     [-0.011820, 0.042940, 0.968881]],
    "tritanopia": [[1.255528, -0.076749, -0.178779],
                   [-0.078411, 0.930809, 0.147602],
                   [0.004733, 0.691367, 0.303900]],
}
VISION = ["normal", *MACHADO_2009]


def _linear(colour) -> np.ndarray:
    c = np.asarray(to_rgb(colour), dtype=float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _simulate(colour, vision: str) -> np.ndarray:
    """Linear sRGB of ``colour`` as seen with ``vision``, clipped to the gamut."""
    rgb = _linear(colour)
    if vision != "normal":
        rgb = np.asarray(MACHADO_2009[vision]) @ rgb
    return np.clip(rgb, 0.0, 1.0)


def _lab(rgb_linear) -> np.ndarray:
    """CIELAB (D65 white) of a linear-sRGB triple (IEC 61966-2-1 matrix)."""
    m = np.array([[0.4124564, 0.3575761, 0.1804375],
                  [0.2126729, 0.7151522, 0.0721750],
                  [0.0193339, 0.1191920, 0.9503041]])
    t = m @ rgb_linear / np.array([0.95047, 1.0, 1.08883])
    f = np.where(t > (6 / 29) ** 3, np.cbrt(t), t / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def _ciede2000(lab1, lab2) -> float:
    """CIEDE2000 colour difference (Sharma, Wu & Dalal 2005, eqs. (1)-(24); kL = kC = kH = 1)."""
    L1, a1, b1 = lab1
    L2, a2, b2 = lab2
    c_bar = (np.hypot(a1, b1) + np.hypot(a2, b2)) / 2
    g = 0.5 * (1 - np.sqrt(c_bar**7 / (c_bar**7 + 25.0**7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1p = np.degrees(np.arctan2(b1, a1p)) % 360 if c1p else 0.0
    h2p = np.degrees(np.arctan2(b2, a2p)) % 360 if c2p else 0.0
    dlp, dcp = L2 - L1, c2p - c1p
    dhp = 0.0 if c1p * c2p == 0 else (h2p - h1p + 180) % 360 - 180
    dHp = 2 * np.sqrt(c1p * c2p) * np.sin(np.radians(dhp) / 2)
    lp_bar, cp_bar = (L1 + L2) / 2, (c1p + c2p) / 2
    if c1p * c2p == 0:
        hp_bar = h1p + h2p
    elif abs(h1p - h2p) <= 180:
        hp_bar = (h1p + h2p) / 2
    else:
        hp_bar = (h1p + h2p + 360) / 2 if h1p + h2p < 360 else (h1p + h2p - 360) / 2
    t = (1 - 0.17 * np.cos(np.radians(hp_bar - 30)) + 0.24 * np.cos(np.radians(2 * hp_bar))
         + 0.32 * np.cos(np.radians(3 * hp_bar + 6)) - 0.20 * np.cos(np.radians(4 * hp_bar - 63)))
    d_theta = 30 * np.exp(-(((hp_bar - 275) / 25) ** 2))
    r_c = 2 * np.sqrt(cp_bar**7 / (cp_bar**7 + 25.0**7))
    s_l = 1 + 0.015 * (lp_bar - 50) ** 2 / np.sqrt(20 + (lp_bar - 50) ** 2)
    s_c = 1 + 0.045 * cp_bar
    s_h = 1 + 0.015 * cp_bar * t
    r_t = -np.sin(np.radians(2 * d_theta)) * r_c
    return float(np.sqrt((dlp / s_l) ** 2 + (dcp / s_c) ** 2 + (dHp / s_h) ** 2
                         + r_t * (dcp / s_c) * (dHp / s_h)))


def _delta_e(c1, c2, vision: str) -> float:
    return _ciede2000(_lab(_simulate(c1, vision)), _lab(_simulate(c2, vision)))


def _contrast(colour, background="white") -> float:
    """WCAG 2.1 contrast ratio (relative luminance of linear sRGB)."""
    weights = np.array([0.2126, 0.7152, 0.0722])
    lum = sorted(float(weights @ _linear(c)) for c in (colour, background))
    return (lum[1] + 0.05) / (lum[0] + 0.05)


# Sharma, Wu & Dalal (2005), Table 1: pairs 1, 7, 17 and 19, printed to 4 decimals.
@pytest.mark.parametrize(("lab1", "lab2", "expected"), [
    ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425),
    ((50.0, 0.0, 0.0), (50.0, -1.0, 2.0), 2.3669),
    ((50.0, 2.5, 0.0), (73.0, 25.0, -18.0), 27.1492),
    ((50.0, 2.5, 0.0), (56.0, -27.0, -3.0), 31.9030),
])
def test_ciede2000_reproduces_sharma_test_data(lab1, lab2, expected):
    # the table prints 4 decimals: agreement to half a unit of the last one
    assert _ciede2000(np.array(lab1), np.array(lab2)) == pytest.approx(expected, abs=0.5e-4)


def test_machado_matrices_keep_white_and_grey():
    # each row of each matrix sums to 1 (to the 6 printed decimals): greys are seen as greys
    for matrix in MACHADO_2009.values():
        assert np.allclose(np.sum(matrix, axis=1), 1.0, atol=3 * 0.5e-6)


@pytest.mark.parametrize("vision", VISION)
def test_palette_colours_stay_apart(vision):
    pairs = [(a, b, _delta_e(a, b, vision))
             for a, b in itertools.combinations(plotting.PALETTE, 2)]
    close = [(a, b, round(d, 1)) for a, b, d in pairs if d < MIN_DELTA_E]
    assert not close, f"{vision}: palette colours closer than CIEDE2000 {MIN_DELTA_E}: {close}"


def test_palette_contrasts_with_the_page():
    low = {c: round(_contrast(c), 2) for c in plotting.PALETTE if _contrast(c) < MIN_CONTRAST}
    assert not low, f"line colours below {MIN_CONTRAST}:1 against white: {low}"


def test_line_cycle_pairs_each_colour_with_its_own_style():
    styles = list(plotting.line_cycle())
    assert [s["color"] for s in styles] == list(plotting.PALETTE)
    assert len({str(s["linestyle"]) for s in styles}) == len(styles)


def test_default_cycle_is_not_safe():
    """Why the book has its own palette: matplotlib's C1 (orange) and C2 (green) merge."""
    assert _delta_e("C1", "C2", "protanopia") < MIN_DELTA_E <= _delta_e("C1", "C2", "normal")
