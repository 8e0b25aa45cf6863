"""Explorer of chapter 6: frozen transfer function against Zadeh's system function, and the
error of the synthesized wind model against the number of soundings.

Everything expensive (the system function on a grid of frequencies and altitudes, and one
synthesis per ensemble size) is computed once, at construction, and cached per process; an
update only indexes, interpolates and moves artists.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import plotting
from ..system_functions import frozen_transfer_function, system_function
from ..wind_models import filter_variance, simulate_profiles, truth_filter
from ..wind_synthesis import synthesize_shaping_filter
from . import Control, Explorer

__all__ = ["WindModelExplorer", "altitude_index", "synthesis_errors", "system_function_grid"]

ALTITUDES = np.linspace(0.0, 20.0, 201)      # km, the chapter's grid
OMEGAS = np.geomspace(0.01, 10.0, 31)        # rad/km
SAMPLE_SIZES = (100, 200, 400, 600)


@lru_cache(maxsize=1)
def system_function_grid() -> np.ndarray:
    """System function H(j omega, h) of the truth filter, shape (len(OMEGAS), len(ALTITUDES))."""
    return system_function(truth_filter(), OMEGAS, ALTITUDES)


def altitude_index(altitude: float) -> int:
    """Index of the point of ALTITUDES nearest to ``altitude`` [km] (clipped to the grid)."""
    from .._validation import as_scalar

    altitude = as_scalar(altitude, "altitude")
    step = ALTITUDES[1] - ALTITUDES[0]
    return int(np.clip(np.rint((altitude - ALTITUDES[0]) / step), 0, ALTITUDES.size - 1))


@lru_cache(maxsize=4)
def synthesis_errors(sizes: tuple = SAMPLE_SIZES, seed: int = 6) -> dict:
    """|sigma^2_model(h)/sigma^2_truth(h) - 1| of the method-1 synthesis for each ensemble
    size (one seeded ensemble each; the ensembles are nested so that larger n adds soundings).
    Returns {"sizes", "error" (len(sizes), len(ALTITUDES)), "median" (over 2-18 km),
    "syntheses" {n: Synthesis}, "profiles" (max(sizes), len(ALTITUDES))}; chapter 6 reuses
    the syntheses rather than repeating them."""
    f = truth_filter()
    truth = filter_variance(f, ALTITUDES)
    profiles = simulate_profiles(f, ALTITUDES, max(sizes), rng=seed)
    inside = (ALTITUDES >= 2.0) & (ALTITUDES <= 18.0)
    err = np.full((len(sizes), ALTITUDES.size), np.nan)
    syntheses = {}
    for k, n in enumerate(sizes):
        syntheses[n] = synthesize_shaping_filter(profiles[:n], ALTITUDES)
        model = filter_variance(syntheses[n].filter, ALTITUDES)
        err[k, 1:] = np.abs(model[1:] / truth[1:] - 1)
    return {"sizes": np.array(sizes), "error": err,
            "median": np.nanmedian(err[:, inside], axis=1), "syntheses": syntheses,
            "profiles": profiles}


class WindModelExplorer(Explorer):
    """Pick an altitude and a frequency: frozen |H_f| against the system function |H| (over
    frequency at the altitude, and over altitude at the frequency), and the synthesis error
    at that altitude against the number of soundings."""

    controls = (
        Control("altitude", "altitude h [km]", 8.0, 1.0, 19.0, 0.1),   # the grid step
        Control("omega", "ω [rad/km]", 0.1, 0.01, 10.0, kind="log"),
    )
    figsize = (Explorer.WIDTH, 4.4)

    def __init__(self):
        self.filter = truth_filter()
        self.H = system_function_grid()
        self.errors = synthesis_errors()
        super().__init__()

    def setup(self, fig):
        start = altitude_index(self.controls[0].value)   # the curves before the first update
        ax1, ax2, ax3 = fig.subplots(1, 3)
        self.axes = (ax1, ax2, ax3)
        (self.l_sys_w,) = ax1.loglog(OMEGAS, np.abs(self.H[:, start]), "C0",
                                     label="system |H|")
        (self.l_frz_w,) = ax1.loglog(OMEGAS, np.abs(self.H[:, start]), "C1--",
                                     label="frozen |H_f|")
        self.v_w = ax1.axvline(0.1, color="0.4", lw=0.8)
        ax1.set_ylim(1e-1, 3e2)
        ax1.legend(loc="lower left", fontsize=11)
        plotting.label(ax1, "ω [rad/km]", "|H| [(m/s) km$^{1/2}$]", "at the chosen altitude")
        (self.l_sys_h,) = ax2.semilogy(ALTITUDES, np.ones_like(ALTITUDES), "C0",
                                       label="system |H|")
        (self.l_frz_h,) = ax2.semilogy(ALTITUDES, np.ones_like(ALTITUDES), "C1--",
                                       label="frozen |H_f|")
        self.v_h = ax2.axvline(8.0, color="0.4", lw=0.8)
        ax2.set_xlim(0, 20)
        ax2.set_ylim(1e-1, 3e2)
        # no title here: the sweep's suptitle sits above this middle panel
        plotting.label(ax2, "altitude h [km]", "|H| [(m/s) km$^{1/2}$]")
        sizes = self.errors["sizes"]
        ax3.loglog(sizes, 100 * self.errors["median"], "C2o-", label="median over 2-18 km")
        ref = 100 * self.errors["median"][0] * np.sqrt(sizes[0] / sizes)
        ax3.loglog(sizes, ref, "0.6", ls=":", label=r"$\propto n^{-1/2}$")
        (self.l_err,) = ax3.loglog(sizes, 100 * self.errors["error"][:, start], "C3s--",
                                   label="at the chosen altitude")
        ax3.set_ylim(0.05, 100)
        ax3.legend(loc="lower left", fontsize=11)
        plotting.label(ax3, "soundings n", "variance error [%]", "synthesized model")
        for ax in self.axes:          # minor ticks on log axes cost most of a redraw
            ax.minorticks_off()
        ax3.set_xticks(sizes, [str(n) for n in sizes])
        self._readout(fig)

    #: The readout line: (clause, widest value) for the left and the middle panel; each value
    #: follows its clause and is the only part redrawn at a frame (matplotlib lays a new
    #: string out glyph by glyph, a third of a blitted frame for the whole line).
    READOUT = (("left: at the grey line of the middle panel, h =", "19.0 km"),
               ("middle: at the grey line on the left, ω =", "0.0123 rad/km"))

    def _readout(self, fig):
        """The clauses of `READOUT` along the bottom (static, in the blitted background) and
        the texts of the two values after them (``t_h``, ``t_w``), in the same monospace."""
        first = self.strip_text(len(self.READOUT))
        renderer = fig.canvas.get_renderer()
        font = {"fontsize": first.get_fontsize(), "family": "monospace", "ha": "left",
                "va": "bottom"}
        x0, y0 = first.get_position()
        width = fig.bbox.width
        space = first.get_fontsize() * 0.6 * fig.dpi / 72 / width   # a monospace advance
        line = 1.3 * first.get_fontsize() / 72 / fig.get_figheight()  # a row, as strip_text
        self.readout, values = [], []
        for k, (clause, widest) in enumerate(self.READOUT):
            # one clause per row, the first on top
            x, y = x0, y0 + (len(self.READOUT) - 1 - k) * line
            text = first if k == 0 else fig.text(x, y, "", **font)
            text.set_position((x, y))
            text.set_text(clause)
            text.set_in_layout(False)
            end = text.get_window_extent(renderer).x1 / width
            value = fig.text(end + space, y, widest, **font)
            value.set_in_layout(False)
            self.readout.append(text)
            values.append(value)
        self.t_h, self.t_w = values

    def animated_artists(self):
        return [self.l_sys_w, self.l_frz_w, self.v_w, self.l_sys_h, self.l_frz_h, self.v_h,
                self.l_err, self.t_h, self.t_w]

    def compute(self, altitude, omega):
        i = altitude_index(altitude)
        x = np.log(omega)
        k = int(np.clip(np.searchsorted(np.log(OMEGAS), x) - 1, 0, OMEGAS.size - 2))
        u = (x - np.log(OMEGAS[k])) / (np.log(OMEGAS[k + 1]) - np.log(OMEGAS[k]))
        H_at_w = (1 - u) * self.H[k] + u * self.H[k + 1]          # over altitude
        Hf_at_w = frozen_transfer_function(self.filter, [omega], ALTITUDES)[:, 0]
        Hf_at_h = frozen_transfer_function(self.filter, OMEGAS, ALTITUDES[i])
        err = np.maximum(100 * self.errors["error"][:, i], 1e-3)
        return {"omega": omega, "h": ALTITUDES[i], "sys_w": np.abs(self.H[:, i]),
                "frz_w": np.abs(Hf_at_h), "sys_h": np.abs(H_at_w), "frz_h": np.abs(Hf_at_w),
                "err": err}

    def draw(self, r):
        self.l_sys_w.set_ydata(r["sys_w"])
        self.l_frz_w.set_ydata(r["frz_w"])
        self.v_w.set_xdata([r["omega"], r["omega"]])
        self.l_sys_h.set_ydata(r["sys_h"])
        self.l_frz_h.set_ydata(r["frz_h"])
        self.v_h.set_xdata([r["h"], r["h"]])
        self.l_err.set_ydata(r["err"])
        self.t_h.set_text(f"{r['h']:.1f} km")
        self.t_w.set_text(f"{r['omega']:.3g} rad/km")
