"""Chapter 2 explorer: a sample path, its up-crossings of a level, and Rice's rate."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator

from .. import level_crossings as lc
from .. import random_processes as rp
from .. import turbulence as tb
from ..plotting import label
from . import Control, Explorer

__all__ = ["CrossingExplorer"]

_N = 2**14            # samples per path
_PATHS = 4            # independent paths counted (one is drawn)
_SPAN = 60.0          # record length in units of 1/bandwidth shown in the top panel
_LEVELS = np.linspace(0.0, 3.5, 15)  # levels (in sigma) at which counts are shown


def _model(shape: str, bandwidth: float, sigma: float):
    """(spectrum callable, sigma_dot [unit/s], note) of the chosen process shape."""
    if shape == "Gaussian spectrum":
        return (lambda w: rp.gaussian_spectrum(w, sigma, bandwidth)), bandwidth * sigma, ""
    if shape == "narrow band (zeta 0.05)":
        return ((lambda w: rp.second_order_spectrum(w, sigma, bandwidth, 0.05)),
                bandwidth * sigma, "")
    # Dryden w with T = ell / V = 1 / bandwidth, cut off at 10 / T: the cut-off sets sigma_dot.
    ell, V = 100.0, 100.0 * bandwidth
    cut = 10.0 * bandwidth

    def spectrum(w):
        return np.where(np.abs(w) <= cut,
                        tb.dryden_spectrum(w, sigma, ell, V=V, component="w",
                                           form="MIL-F-8785C"), 0.0)

    m = rp.spectral_moments(lambda w: tb.dryden_spectrum(w, sigma, ell, V=V, component="w",
                                                         form="MIL-F-8785C"), omega_max=cut)
    return spectrum, m.sigma_dot, f"Dryden cut at {cut:.3g} rad/s keeps {m.sigma:.3g} of sigma"


class CrossingExplorer(Explorer):
    """Choose a spectrum shape, a bandwidth and a level; see a sample path with its
    up-crossings, and Rice's predicted rate (Etkin (2.6,43)) against the rate counted on
    four independent simulated paths (``flightlib.random_processes.gaussian_process``).

    The Dryden vertical gust spectrum falls as omega**-2, so its slope variance, and with it
    the crossing rate, is infinite; the explorer cuts it at ten times its corner frequency
    and says so: the predicted rate is that of the cut spectrum.
    """

    controls = (
        Control("shape", "spectrum", "Gaussian spectrum", kind="choice",
                options=("Gaussian spectrum", "narrow band (zeta 0.05)", "Dryden w, cut")),
        Control("level", "level v/σ [-]", 1.5, 0.0, 3.5, 0.05),
        Control("bandwidth", "bandwidth Ω [rad/s]", 1.0, 0.2, 5.0, kind="log"),
        Control("seed", "seed", 1, 0, 20, 1, kind="int"),
    )
    figsize = (Explorer.WIDTH, 6.2)

    def setup(self, fig):
        self.ax_x, self.ax_r = fig.subplots(2, 1, height_ratios=[1.2, 1])
        (self.path,) = self.ax_x.plot([], [], lw=0.8, color="C0", label="sample path v(t)")
        (self.line,) = self.ax_x.plot([], [], color="C3", lw=1.2, label="level v")
        (self.ups,) = self.ax_x.plot([], [], "v", color="C3", ms=6, linestyle="none",
                                     label="up-crossings")
        # No axes title: the static sweep puts its own title at the top of the figure.
        label(self.ax_x, "Ω t [-]  (time in units of 1/bandwidth)", "v / σ [-]")
        self.ax_x.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, frameon=False)
        self.ax_x.set_xlim(0.0, _SPAN)
        self.ax_x.set_ylim(-4.0, 4.0)
        self.ax_x.set_yticks([-3.0, 0.0, 3.0])
        self.ax_x.xaxis.set_major_locator(MaxNLocator(6))
        levels = np.linspace(0.0, 3.5, 200)
        (self.rice,) = self.ax_r.semilogy(levels, np.ones_like(levels), color="k",
                                          label="Rice (2.6,43)")
        (self.counted,) = self.ax_r.semilogy([], [], "o", color="C0", ms=5, mfc="none",
                                             linestyle="none", label="counted, 4 paths")
        (self.here,) = self.ax_r.semilogy([], [], "s", color="C3", ms=8, linestyle="none",
                                          label="chosen level")
        label(self.ax_r, "level v/σ [-]", "rate / Rice rate at v = 0 [-]")
        self.ax_r.set_xlim(0.0, 3.6)
        self.ax_r.set_ylim(1e-4, 3.0)
        # Light axes: no minor ticks on the log scale, few major ones (a redraw's cost is
        # mostly tick labels).
        self.ax_r.yaxis.set_major_locator(LogLocator(base=10.0, numticks=5))
        self.ax_r.yaxis.set_minor_locator(NullLocator())
        self.ax_r.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        self.info = self.strip_text(2)
        self._levels = levels

    def _paths(self, shape, bandwidth, seed):
        """What does not depend on the level (the paths, their rms and the counts at
        `_LEVELS`, the predicted sigma), kept for the last setting: a drag of the level
        slider recomputes only the crossings of the chosen level."""
        key = (shape, float(bandwidth), int(seed))
        if getattr(self, "_paths_key", None) != key:
            sigma = 1.0
            spectrum, sigma_dot, note = _model(shape, float(bandwidth), sigma)
            duration = 600.0 / bandwidth
            dt = duration / _N
            rec = rp.gaussian_process(spectrum, duration, dt, rng=int(seed), n_paths=_PATHS)
            counts = np.array([lc.count_upcrossings(rec.x, v * sigma).sum() for v in _LEVELS])
            # Predicted with the spectrum's own sigma (the Dryden cut lowers it slightly).
            sig_pred = sigma if not note else rp.spectral_moments(spectrum, omega_max=20 *
                                                                  bandwidth).sigma
            shown = rec.t < _SPAN / bandwidth
            self._paths_value = {
                "rec": rec, "sigma": sigma, "sigma_dot": sigma_dot, "note": note,
                "duration": duration, "counts": counts, "sig_pred": sig_pred,
                "rms": float(np.sqrt(np.mean(rec.x**2))),   # normalise by the sample rms
                "t": rec.t[shown] * bandwidth, "x": rec.x[0, shown]}
            self._paths_key = key
        return self._paths_value

    def compute(self, shape, level, bandwidth, seed):
        d = self._paths(shape, bandwidth, seed)
        rec, sigma, sigma_dot, note = d["rec"], d["sigma"], d["sigma_dot"], d["note"]
        duration, counts, sig_pred, s = d["duration"], d["counts"], d["sig_pred"], d["rms"]
        total = _PATHS * duration
        n_here = int(lc.count_upcrossings(rec.x, level * sigma).sum())
        t, x = d["t"], d["x"]
        up = np.flatnonzero((x[:-1] < level * sigma) & (x[1:] >= level * sigma)) + 1
        nu0 = float(lc.crossing_rate(0.0, sig_pred, sigma_dot))  # normalises the plot
        return {
            "t": t, "x": x / sigma, "level": level, "t_up": t[up], "nu0": nu0,
            "rice": lc.crossing_rate(self._levels * sigma, sig_pred, sigma_dot) / nu0,
            "counts": counts / total / nu0, "n_here": n_here, "total": total,
            "pred_here": float(lc.crossing_rate(level * sigma, sig_pred, sigma_dot)),
            "rms": s, "note": note,
        }

    def draw(self, r):
        self.path.set_data(r["t"], r["x"])
        self.line.set_data([0.0, _SPAN], [r["level"], r["level"]])
        self.ups.set_data(r["t_up"], np.full(r["t_up"].shape, r["level"]))
        self.rice.set_ydata(r["rice"])
        ok = r["counts"] > 0
        self.counted.set_data(_LEVELS[ok], r["counts"][ok])
        rate_here = r["n_here"] / r["total"]
        self.here.set_data([r["level"]] if r["n_here"] else [],
                           [rate_here / r["nu0"]] if r["n_here"] else [])
        se = math.sqrt(max(r["n_here"], 1)) / r["total"]  # Poisson-like standard error
        text = (f"at the chosen level: predicted {r['pred_here']:.4g} /s, counted "
                f"{rate_here:.4g} ± {se:.2g} /s ({r['n_here']} events)\n"
                f"sample rms {r['rms']:.3f}")
        if r["note"]:
            text += "; " + r["note"]
        self.info.set_text(text)

    def animated_artists(self):
        # Axis limits and labels never change, so the base class can blit these alone.
        return [self.path, self.line, self.ups, self.rice, self.counted, self.here, self.info]
