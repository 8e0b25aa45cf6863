"""Chapter 3 explorer: one second-order system seen five ways (s-plane, impulse, step, Bode,
Nyquist)."""

from __future__ import annotations

import numpy as np

from .. import admittances
from ..linear_systems import modal_properties
from ..plotting import label, mark_unstable_region
from . import Control, Explorer

__all__ = ["SecondOrderExplorer"]


class SecondOrderExplorer(Explorer):
    r"""The second-order building block G = omega_n^2 / (s^2 + 2 zeta omega_n s + omega_n^2).

    This is Etkin's (3.4,11) divided by its static gain K = 1/omega_n^2, so that every panel
    shows the normalised quantities of Figs 3.10, 3.11 and 3.15-3.17: the poles with the
    circle |s| = omega_n, the impulsive admittance h/(K omega_n) (bounded by 1), the
    indicial admittance A/K, the magnification factor M [dB] and phase phi [deg] against
    omega, and the vector plot G/K.
    The closed forms come from `flightlib.admittances`; the measures of the mode (period,
    time to half, damping ratio) from `flightlib.linear_systems.modal_properties`.
    """

    controls = (
        Control("zeta", "ζ [-]", 0.3, 0.0, 2.0, 0.01),
        Control("omega_n", "ω_n [rad/s]", 1.0, 0.3, 5.0, kind="log"),
    )
    figsize = (Explorer.WIDTH, 6.6)
    S_XLIM = (-6.0, 1.5)
    S_YLIM = (-5.5, 5.5)
    n_time = 240
    n_freq = 240

    def setup(self, fig):
        axes = fig.subplots(2, 3)
        self.ax_s, self.ax_h, self.ax_a = axes[0]
        self.ax_m, self.ax_p, self.ax_n = axes[1]
        self.t = np.linspace(0.0, 15.0, self.n_time)
        self.omega = np.geomspace(0.01, 100.0, self.n_freq)
        zeros = np.zeros(self.n_time)
        # s-plane: poles, the circle |s| = omega_n and the unstable half plane
        mark_unstable_region(self.ax_s)
        self.ax_s.axhline(0.0, color="0.6", lw=0.8)
        self.ax_s.axvline(0.0, color="0.6", lw=0.8)
        (self.circle,) = self.ax_s.plot([], [], ":", color="0.5", lw=1)
        (self.poles,) = self.ax_s.plot([], [], "x", ms=10, mew=2.2, color="C3")
        (self.poles_out,) = self.ax_s.plot([], [], "<", ms=7, color="C3", mfc="none")
        label(self.ax_s, r"Re $s$ [1/s]", r"Im $s$ [rad/s]", r"poles ($\cdots$ $|s|=\omega_n$)")
        self.ax_s.set_xlim(*self.S_XLIM)
        self.ax_s.set_ylim(*self.S_YLIM)
        # impulse and step
        (self.h,) = self.ax_h.plot(self.t, zeros, "C0", lw=1.6)
        label(self.ax_h, "t [s]", r"$h/(K\omega_n)$ [-]", "impulse response (3.4,12)")
        self.ax_h.set_xlim(self.t[0], self.t[-1])
        self.ax_h.set_ylim(-1.0, 1.0)
        (self.a,) = self.ax_a.plot(self.t, zeros, "C1", lw=1.6)
        self.ax_a.axhline(1.0, color="0.6", lw=0.8, ls="--")
        label(self.ax_a, "t [s]", r"$A/K$ [-]", "step response (3.4,21)")
        self.ax_a.set_xlim(self.t[0], self.t[-1])
        self.ax_a.set_ylim(0.0, 2.0)
        # Bode
        (self.mag,) = self.ax_m.semilogx(self.omega, np.zeros(self.n_freq), "C2", lw=1.6)
        (self.mark_m,) = self.ax_m.plot([], [], "o", ms=4, color="k")
        label(self.ax_m, r"$\omega$ [rad/s]", r"$20\log_{10}M$ [dB]", "Bode: magnification")
        self.ax_m.set_xlim(self.omega[0], self.omega[-1])
        self.ax_m.set_ylim(-60.0, 30.0)
        (self.phase,) = self.ax_p.semilogx(self.omega, np.zeros(self.n_freq), "C4", lw=1.6)
        (self.mark_p,) = self.ax_p.plot([], [], "o", ms=4, color="k")
        label(self.ax_p, r"$\omega$ [rad/s]", r"$\phi$ [deg]", "Bode: phase (3.4,32)")
        self.ax_p.set_xlim(self.omega[0], self.omega[-1])
        self.ax_p.set_ylim(-190.0, 10.0)
        # Nyquist
        self.ax_n.axhline(0.0, color="0.6", lw=0.8)
        self.ax_n.axvline(0.0, color="0.6", lw=0.8)
        (self.nyq,) = self.ax_n.plot([], [], "C5", lw=1.6)
        (self.mark_n,) = self.ax_n.plot([], [], "o", ms=4, color="k")
        label(self.ax_n, r"Re $G/K$", r"Im $G/K$", r"Nyquist ($\bullet$: $\omega=\omega_n$)")
        self.ax_n.set_xlim(-3.0, 3.0)
        self.ax_n.set_ylim(-5.5, 1.0)
        # fixed ticks and title positions: a full redraw (the static sweep renders every
        # frame in full) then skips the tick locators and the title placement
        from matplotlib.ticker import NullLocator

        ticks = {self.ax_s: ([-6, -4, -2, 0], [-4, -2, 0, 2, 4]),
                 self.ax_h: ([0, 5, 10, 15], [-1, -0.5, 0, 0.5, 1]),
                 self.ax_a: ([0, 5, 10, 15], [0, 0.5, 1, 1.5, 2]),
                 self.ax_m: ([1e-2, 1e-1, 1, 10, 100], [-60, -40, -20, 0, 20]),
                 self.ax_p: ([1e-2, 1e-1, 1, 10, 100], [-180, -135, -90, -45, 0]),
                 self.ax_n: ([-3, -2, -1, 0, 1, 2, 3], [-5, -4, -3, -2, -1, 0, 1])}
        for ax, (xt, yt) in ticks.items():
            ax.set_xticks(xt)
            ax.set_yticks(yt)
            ax.xaxis.set_minor_locator(NullLocator())
            ax.set_title(ax.get_title(), y=1.0, pad=4)
        self.info = self.strip_text(1)

    def compute(self, zeta, omega_n):
        K = 1.0 / omega_n**2  # static gain of (3.4,11)
        h = admittances.second_order_impulse(self.t, zeta, omega_n) / K
        a = admittances.second_order_indicial(self.t, zeta, omega_n) / K
        fr = admittances.second_order_frequency_response(self.omega, zeta, omega_n)
        at_n = admittances.second_order_frequency_response([omega_n], zeta, omega_n)
        poles = np.roots([1.0, 2 * zeta * omega_n, omega_n**2])
        mode = modal_properties(poles[np.argmax(poles.imag)])
        return {"h": h, "a": a, "db": fr.decibels, "phi": np.degrees(fr.phi),
                "nyq": fr.G_over_K, "poles": poles, "omega_n": omega_n, "zeta": zeta,
                "at_n": (float(at_n.decibels[0]), float(np.degrees(at_n.phi[0])),
                         complex(at_n.G_over_K[0])), "mode": mode}

    def animated_artists(self):
        return [self.circle, self.poles, self.h, self.a, self.mag, self.mark_m, self.phase,
                self.mark_p, self.nyq, self.mark_n, self.info]

    def draw(self, r):
        # every axis keeps fixed limits, so the background is cached and only the lines are
        # redrawn (blitting); poles beyond the s-plane window are pinned to its left edge
        p, wn = r["poles"], r["omega_n"]
        (x0, x1), (y0, y1) = self.S_XLIM, self.S_YLIM
        inside = (p.real >= x0) & (p.imag >= y0) & (p.imag <= y1)
        self.poles.set_data(p.real[inside], p.imag[inside])
        self.poles_out.set_data(np.full(int((~inside).sum()), x0 + 0.03 * (x1 - x0)),
                                np.clip(p.imag[~inside], y0, y1))
        th = np.linspace(0.0, 2 * np.pi, 73)
        self.circle.set_data(wn * np.cos(th), wn * np.sin(th))
        self.h.set_ydata(r["h"] / wn)
        self.a.set_ydata(r["a"])
        self.mag.set_ydata(np.clip(r["db"], -80.0, 60.0))
        self.phase.set_ydata(r["phi"])
        db_n, phi_n, g_n = r["at_n"]
        self.mark_m.set_data([wn], [min(db_n, 60.0)])
        self.mark_p.set_data([wn], [phi_n])
        g = r["nyq"]
        finite = np.isfinite(g)
        self.nyq.set_data(g.real[finite], g.imag[finite])
        if np.isfinite(g_n):
            self.mark_n.set_data([g_n.real], [g_n.imag])
        else:
            self.mark_n.set_data([], [])
        m = r["mode"]
        if m.oscillatory and r["zeta"] < 1:
            over = np.exp(-np.pi * r["zeta"] / np.sqrt(1 - r["zeta"] ** 2))
            text = (f"λ = {m.n:.3g} ± {m.omega:.3g}i   T = {m.period:.3g} s   "
                    f"t_half = {m.time_to_half_or_double:.3g} s   overshoot {100 * over:.1f} %")
        else:
            kind = "two real roots" if r["zeta"] > 1 else "double root (critical)"
            text = "λ = " + ", ".join(f"{z.real:.3g}" for z in np.sort(p.real)) + f"   {kind}"
        self.info.set_text(text)
