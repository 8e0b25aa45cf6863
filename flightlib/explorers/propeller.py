"""Chapter 5 explorer: a propeller sweeping a sinusoidal gust; line spectrum and load history."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.ticker import NullLocator

from .. import propeller as pr
from ..plotting import label
from . import Control, Explorer

__all__ = ["PropellerGustExplorer"]

_P_SHOWN = 12          # harmonics |p| <= 12 are drawn (four blade orders of a 3-blade propeller)
_REVS = 3              # revolutions of load history
# the Sears options: the control's label -> the Propeller's sears mode
_SEARS = {"quasi-static": "none", "1/rev modulus": "modulus", "per-line": "per-line"}


class PropellerGustExplorer(Explorer):
    r"""Barlow's eq. (75) at work on the chapter's generic propeller.

    A frozen vertical gust ``w' = cos 2 pi k.r'`` of wavelength Lambda, its wave vector in the
    vertical plane of the flight path at angle psi from it, is swept by a B-blade propeller at
    advance ratio J = pi lambda. Left: the normal-force lines |Z_w| at f_o = f_eff + p, only at
    multiples of B (the blade-sum rule), with the point approximation's |Z_w| for reference.
    Right: the normal force over three revolutions from the lines (the series), with dots from
    the direct time-domain sweep of the blades (`simulate_gust_response`): they coincide. It is
    shown relative to the point approximation's |Z_w|, the response to a gust uniform over the
    disk.

    The Sears control chooses the sections: quasi-static (the chapter's model), the
    once-per-revolution modulus |S(k_r)| (the chapter's reading of Barlow's factor), or the
    per-line factor. The per-line factor acts on the lines only (it is a frequency-domain
    operation), so with it the time-domain sweep, which is quasi-static, is not drawn, and the
    readout says so.
    """

    # The continuous controls first: the first slider is the one a reader drags (five
    # blade counts make a poor drag), and the one the chapter's static sweep scrubs.
    controls = (
        Control("wavelength", "gust wavelength Λ/R", 4.0, 0.5, 50.0, kind="log"),
        Control("psi", "wave direction from flight path ψ [deg]", 60.0, 0.0, 90.0, 1.0),
        Control("J", "advance ratio J = U/nD", 0.785, 0.3, 1.5, 0.005),
        Control("blades", "blades B", 3, 2, 6, 1, kind="int"),
        Control("sears", "sections", "quasi-static", kind="choice", options=tuple(_SEARS)),
    )
    figsize = (Explorer.WIDTH, 4.4)

    def setup(self, fig):
        # fixed axes boxes instead of the constrained layout, which would be solved again at
        # every full redraw (what each frame of the static sweep pays)
        fig.set_layout_engine("none")
        # room above for the sweep title, below for the readout line
        self.ax_f = fig.add_axes((0.075, 0.25, 0.36, 0.63))
        self.ax_t = fig.add_axes((0.55, 0.25, 0.42, 0.63))
        self.ax_f.set_yscale("log")
        self.ax_f.yaxis.set_minor_locator(NullLocator())
        self.ax_f.set_ylim(1e-7, 1e-1)
        self.ax_f.set_xlim(-_P_SHOWN - 2, _P_SHOWN + 2)
        label(self.ax_f, "output frequency f_o [shaft orders]", "|Z_w| [-]",
              "lines of eq. (75)")
        self.stems = self.ax_f.vlines([], 1e-9, 1e-9, color="C0", lw=2)
        (self.heads,) = self.ax_f.plot([], [], "o", color="C0", ms=4)
        self.point = self.ax_f.axhline(1e-9, color="C3", ls="--", lw=1, label="point approx.")
        self.ax_f.legend(loc="upper right", fontsize=11)
        self.t = np.linspace(0.0, 2 * np.pi * _REVS, 361)
        self.t_sim = self.t[::12]
        (self.series,) = self.ax_t.plot(self.t / (2 * np.pi), 0 * self.t, color="C0", lw=1.5,
                                        label="series, eq. (75)")
        (self.sim,) = self.ax_t.plot(self.t_sim / (2 * np.pi), 0 * self.t_sim, "o", ms=4,
                                     mfc="none", color="k", label="blade sweep, eq. (57)")
        self.ax_t.set_xlim(0, _REVS)
        # normalised by the point-approximation amplitude: fixed limits, so every update is a
        # cheap blitted redraw (the ratio never exceeds 2, reached by B = 2 in a uniform gust)
        self.ax_t.set_ylim(-2.2, 2.2)
        label(self.ax_t, "time Ω t / 2π [revolutions]", "Z / |Z_w| of the point approx. [-]",
              "normal force history")
        self.ax_t.legend(loc="upper right", fontsize=11)
        self.info = self.strip_text(1)

    def _propeller(self, J, blades, sears):
        """The propeller, its azimuth harmonics and the point approximation's |Z_w|, which
        depend on J, B and the sections only: kept for the last triple, so that a drag of the
        gust's wavelength or direction skips them (they are two fifths of an update). With
        the per-line factor the harmonics are the library's own (split into lift and drag)
        and the point level depends on f_eff, so both are None here."""
        if sears not in _SEARS:
            raise ValueError(f"sears must be one of {tuple(_SEARS)}, got {sears!r}")
        key = (float(J), int(blades), sears)
        if getattr(self, "_propeller_key", None) != key:
            prop = pr.generic_three_blade(blades=int(blades), advance_ratio=float(J) / math.pi,
                                          sears=_SEARS[sears])
            if prop.sears == "per-line":
                harmonics = point = None
            else:
                harmonics = pr.azimuth_harmonics(prop)
                l, h = harmonics               # point approximation, p = 0: B int h^0 d eta
                point = prop.blades * abs(np.sum(h[2, 2, list(l).index(0)] * prop.nodes[1]))
            self._propeller_value = (prop, harmonics, point)
            self._propeller_key = key
        return self._propeller_value

    def _harmonic_phases(self, p):
        """exp(j p t) on the history's time grid, shape (len(t), len(p)), for the harmonics
        p = B q of a set of lines; kept per set (a drag of the wavelength meets a handful, as
        the number of lines above rounding level grows with k_a)."""
        key = (int(p[0]), int(p[-1]), p.size)
        cache = self.__dict__.setdefault("_phases", {})
        if key not in cache:
            if len(cache) >= 32:
                cache.pop(next(iter(cache)))
            cache[key] = np.exp(1j * np.outer(self.t, p))
        return cache[key]

    def compute(self, wavelength, psi, J, blades, sears):
        lam_w = float(wavelength)
        if not lam_w > 0:
            raise ValueError(f"wavelength must be positive, got {wavelength}")
        prop, harmonics, point = self._propeller(J, blades, sears)
        a = math.radians(float(psi))
        k = np.array([math.cos(a), 0.0, math.sin(a)]) / lam_w            # cycles per radius
        lines = pr.propeller_transfer_lines(prop, k, 0.0, harmonics=harmonics)
        Zw = lines.amplitude[2, 2]                                         # Z from w'
        # real gust cos(2 pi k.r') = (e^{+} + e^{-})/2; a real kernel maps e^{-} to the
        # conjugate. exp(j f_o t) = exp(j f_eff t) exp(j p t), the second factor kept per set
        # of harmonics. The sum over the lines is an einsum, not a matrix product: numpy's
        # matrix-vector product goes to OpenBLAS, whose second thread, woken for it, then
        # spins for tens of milliseconds on the other core (the browser's, during a drag)
        phases = np.einsum("tp,p->t", self._harmonic_phases(lines.p), Zw)
        series = np.real(np.exp(1j * lines.f_eff * self.t) * phases)
        if prop.sears == "per-line":
            # the element meets a uniform gust at f_eff: the point level at that frequency;
            # no time-domain sweep exists for a frequency-domain factor
            p0, A0 = pr.point_lines(prop, f_eff=lines.f_eff)
            point = float(abs(A0[2, 2, list(p0).index(0)]))
            sim = np.full(self.t_sim.size, np.nan)
        else:
            sim = np.real(pr.simulate_gust_response(prop, k, 0.0, self.t_sim)[2, 2])
        return {"f": lines.f_o, "p": lines.p, "amp": np.abs(Zw), "series": series, "sim": sim,
                "point": point, "f_eff": lines.f_eff, "k_a": lines.k_a, "B": prop.blades,
                "swept": prop.sears != "per-line"}

    def animated_artists(self):
        return [self.stems, self.heads, self.point, self.series, self.sim, self.info]

    def draw(self, r):
        shown = (np.abs(r["p"]) <= _P_SHOWN) & (r["amp"] > 1e-9)
        f, amp = r["f"][shown], r["amp"][shown]
        self.stems.set_segments([((x, 1e-9), (x, y)) for x, y in zip(f, amp, strict=True)])
        self.heads.set_data(f, amp)
        self.point.set_ydata([r["point"], r["point"]])
        self.series.set_ydata(r["series"] / r["point"])
        self.sim.set_ydata(r["sim"] / r["point"])
        big = amp.max() if amp.size else 0.0
        strong = int(np.sum(amp > 1e-3 * big)) if amp.size else 0
        if self.drafting:
            # a draft during a drag leaves the readout out (its text costs a third of the
            # redraw); the frame drawn once the slider rests has it
            self.info.set_text("")
            return
        note = "" if r["swept"] else "; per-line factor: series only (the sweep is quasi-static)"
        self.info.set_text(f"f_eff = {r['f_eff']:.3f}, blade freq. = {r['B']}, "
                           f"k_a = {r['k_a']:.3f} cycles/R, lines > 1e-3 max: {strong}{note}")
