"""Chapter 3 explorer: one second-order system seen five ways (s-plane, impulse, step, Bode,
Nyquist), and two schematic figures of the chapter (the example system and its blocks)."""

from __future__ import annotations

import numpy as np

from .. import admittances
from ..linear_systems import modal_properties
from ..plotting import label, mark_unstable_region
from . import Control, Explorer

__all__ = ["SecondOrderExplorer", "draw_example_system", "draw_block_diagram"]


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
    figsize = (11.0, 7.2)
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


# --------------------------------------------------------------------------------------
# Chapter figures (schematics, no data)
# --------------------------------------------------------------------------------------
def _spring(ax, x0, x1, y, n=6, amp=0.08, **kw):
    xs = np.linspace(x0, x1, 2 * n + 3)
    ys = np.full(xs.size, y)
    ys[2:-2:2] += amp
    ys[3:-2:2] -= amp
    return ax.plot(xs, ys, color="k", lw=1, **kw)[0]


def draw_example_system(ax):
    """A stand-in for Etkin's Fig. 3.1: masses m1, m2 and a rigid bar m3 (coordinates x3, x4
    of its two ends) joined by springs k1-k5 and a damper c, forces f1 and f2, and a
    transducer T whose voltage e is proportional to x2 - x1. Returns the axes."""
    from matplotlib.patches import Rectangle

    ax.set_xlim(-0.2, 10.2)
    ax.set_ylim(-1.6, 1.9)
    ax.set_axis_off()
    ax.fill_between([-0.2, 0.0], -1.3, 1.3, color="0.8", hatch="///")
    ax.fill_between([10.0, 10.2], -1.3, 1.3, color="0.8", hatch="///")
    boxes = {"m1": (1.6, 0.0), "m2": (4.4, 0.0)}
    for name, (x, y) in boxes.items():
        ax.add_patch(Rectangle((x, y - 0.45), 1.0, 0.9, fc="#dbe9f6", ec="k"))
        ax.text(x + 0.5, y, f"${name[0]}_{name[1]}$", ha="center", va="center")
    ax.add_patch(Rectangle((7.2, -1.2), 0.35, 2.4, fc="#f6e3db", ec="k"))  # the bar m3
    ax.text(7.37, 1.4, "$m_3$ (bar)", ha="center")
    _spring(ax, 0.0, 1.6, 0.0)
    ax.text(0.8, 0.25, "$k_1$", ha="center")
    ax.plot([7.55, 8.55], [0.45, 0.45], "k", lw=1)  # damper c, top of the bar to the base
    ax.add_patch(Rectangle((8.55, 0.33), 0.5, 0.24, fc="w", ec="k"))
    ax.plot([8.85, 10.0], [0.45, 0.45], "k", lw=1)
    ax.text(8.8, 0.1, "$c$", ha="center")
    _spring(ax, 2.6, 4.4, 0.0)
    ax.text(3.5, 0.25, "$k_2$", ha="center")
    _spring(ax, 5.4, 7.2, 0.0)
    ax.plot([5.4, 7.2], [0.0, 0.0], alpha=0)
    ax.text(6.3, 0.25, "$k_3$", ha="center")
    _spring(ax, 7.55, 10.0, 0.9)
    _spring(ax, 7.55, 10.0, -0.9)
    ax.text(8.8, 1.15, "$k_4$", ha="center")
    ax.text(8.8, -1.35, "$k_5$", ha="center")
    for x, name in ((2.1, "f_1"), (4.9, "f_2")):
        ax.annotate(f"${name}$", (x, 0.45), (x, 1.35), ha="center",
                    arrowprops={"arrowstyle": "->"})
    ax.plot([2.1, 2.1, 4.9, 4.9], [-0.45, -1.0, -1.0, -0.45], "C2", lw=1.2)
    ax.text(3.5, -1.3, "transducer T: $e = \\kappa (x_2 - x_1)$", ha="center", color="C2")
    for x, y, name in ((1.75, 1.65, "x_1"), (4.55, 1.65, "x_2"), (6.85, 0.9, "x_3"),
                       (6.85, -0.9, "x_4")):
        ax.text(x, y, f"${name}\\rightarrow$", ha="center", va="center", fontsize=9,
                color="0.3")
    return ax


def draw_block_diagram(ax):
    """Fig. 3.2 in miniature: (a) f1, f2 -> S -> e; (b) the subsystems of the example with
    the spring forces s_i and damper force d passed between them. Returns the axes."""
    from matplotlib.patches import FancyBboxPatch

    ax.set_xlim(0, 12)
    ax.set_ylim(-0.3, 5.2)
    ax.set_axis_off()

    def block(x, y, text, w=1.6, h=0.8):
        ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.05",
                                    fc="#eef3e2", ec="k"))
        ax.text(x, y, text, ha="center", va="center", fontsize=10)

    def arrow(x0, y0, x1, y1, text="", dy=0.18):
        ax.annotate("", (x1, y1), (x0, y0), arrowprops={"arrowstyle": "->", "lw": 1})
        if text:
            ax.text((x0 + x1) / 2, (y0 + y1) / 2 + dy, text, ha="center", fontsize=9)

    ax.text(0.1, 4.8, "(a)", fontsize=10)
    block(6.0, 4.4, "S")
    arrow(3.6, 4.6, 5.2, 4.6, "$f_1$")
    arrow(3.6, 4.2, 5.2, 4.2, "$f_2$", dy=-0.35)
    arrow(6.8, 4.4, 8.4, 4.4, "$e$")
    ax.text(0.1, 2.9, "(b)", fontsize=10)
    xs = {"S1": 2.0, "S2": 5.0, "S3": 8.0, "T": 10.8}
    for name, x in xs.items():
        block(x, 1.6, {"S1": "$S_1$: $m_1$", "S2": "$S_2$: $m_2$", "S3": "$S_3$: bar",
                       "T": "T"}[name])
    arrow(2.0, 3.0, 2.0, 2.0)
    arrow(5.0, 3.0, 5.0, 2.0)
    ax.text(2.25, 2.7, "$f_1$", fontsize=9)
    ax.text(5.25, 2.7, "$f_2$", fontsize=9)
    arrow(2.8, 1.8, 4.2, 1.8, "$s_2$")
    arrow(4.2, 1.4, 2.8, 1.4, "$-s_2$", dy=-0.4)
    arrow(5.8, 1.8, 7.2, 1.8, "$s_3$")
    arrow(7.2, 1.4, 5.8, 1.4, "$-s_3$", dy=-0.4)
    ax.annotate("", (10.0, 1.9), (2.0, 2.0), arrowprops={
        "arrowstyle": "->", "connectionstyle": "arc3,rad=-0.25", "lw": 0.8, "color": "C2"})
    ax.annotate("", (10.0, 1.3), (5.0, 1.2), arrowprops={
        "arrowstyle": "->", "connectionstyle": "arc3,rad=0.3", "lw": 0.8, "color": "C2"})
    ax.text(6.5, 0.05, "$x_1$, $x_2$ to the transducer", color="C2", ha="center", fontsize=9)
    arrow(11.6, 1.6, 12.0, 1.6)
    ax.text(11.8, 2.0, "$e$", ha="center")
    ax.text(2.0, 0.55, "$s_1$: base", ha="center", fontsize=8)
    ax.text(8.0, 0.55, "$s_4$, $s_5$, $d$: base", ha="center", fontsize=8)
    return ax
