"""Chapter 4 explorer: move M_w, M_u or Z_w and watch the roots, their names and the response."""

from __future__ import annotations

import numpy as np

from .. import aircraft, modes
from ..plotting import label, mark_unstable_region
from . import Control, Explorer

__all__ = ["ModesExplorer"]

#: One colour per mode name (matplotlib's default cycle).
COLOURS = {
    "phugoid": "C0", "short period": "C1", "third oscillatory": "C2", "tuck": "C3",
    "aperiodic phugoid": "C9", "aperiodic short period": "C5", "pitch divergence": "C3",
    "slow aperiodic": "C9", "fast real": "C5", "slow divergence": "C3", "fast divergence": "C3",
}
_T_END = 300.0                 # response window [s]: three phugoid periods
_W0 = 2.0                      # initial vertical-velocity disturbance [m/s] (alpha ~ 0.5 deg)
_THETA_LIMIT = 20.0            # [deg] where a growing response stops being drawn: far beyond
                               # the small angles of the linear model (McLean 3.1: 15 deg is
                               # already large), so its time to get there is what is shown
_SPANS = (0.5, 1.0, 2.0, 5.0, 10.0, _THETA_LIMIT)   # discrete y ranges [deg]: few full redraws


class ModesExplorer(Explorer):
    """The Boeing 747 cruise case with one, two or three derivatives changed.

    The left panels are the s-plane (the whole, and a zoom on the slow roots), with each root
    coloured and labelled by its name from `flightlib.modes.classify_longitudinal_modes`; the
    grey crosses are the unmodified 747. The right panel is the pitch-attitude response to an
    initial vertical-velocity disturbance w(0) = 2 m/s, from
    `flightlib.modes.free_response`; a response that grows past +-20 deg is drawn up to that
    point, marked there and the time it took is printed (a divergence shown as a divergence,
    not clipped into flat tops), and the roots' figures are listed below it. Lowering M_u
    past M_u* = Z_u M_w/Z_w gives the tuck mode; raising M_w (moving the c.g. aft) first makes
    the phugoid a growing oscillation (near M_w = -6.4e-4), then the short period aperiodic
    (near -1.3e-4), and later the growing pair splits into two growing real roots (near
    1.0e-3); Z_w mainly sets the short-period damping.
    """

    controls = (
        Control("M_w", "M_w [1/(m s)]", -3.481e-3, -0.010, 0.003, 1e-4),
        Control("M_u", "M_u [1/(m s)]", 3.548e-4, -3.0e-3, 1.0e-3, 5e-5),
        Control("Z_w", "Z_w [1/s]", -0.3149, -1.0, -0.05, 0.005),
    )
    figsize = (Explorer.WIDTH, 6.0)

    def setup(self, fig):
        self.base = aircraft.b747_longitudinal()
        fig.suptitle(" ")  # reserves the room Explorer.sweep writes its title in
        grid = fig.add_gridspec(2, 2, width_ratios=[1.0, 1.25])
        self.ax_full = fig.add_subplot(grid[0, 0])
        self.ax_zoom = fig.add_subplot(grid[1, 0])
        right = grid[:, 1].subgridspec(2, 1, height_ratios=[2.6, 1.0])
        self.ax_th = fig.add_subplot(right[0])
        self.ax_info = fig.add_subplot(right[1])
        self.ax_info.set_axis_off()
        ref = np.linalg.eigvals(modes.longitudinal_matrix(self.base))
        limits = {self.ax_full: ((-1.6, 0.8), (-1.8, 1.8)),
                  self.ax_zoom: ((-0.12, 0.12), (-0.15, 0.15))}
        self.markers, self.names = {}, {}
        for ax, (xl, yl) in limits.items():
            mark_unstable_region(ax)
            ax.axhline(0, color="0.6", lw=0.8, zorder=0)
            ax.axvline(0, color="0.6", lw=0.8, zorder=0)
            ax.plot(ref.real, ref.imag, "x", color="0.7", ms=7, mew=1.5)
            self.markers[ax] = [ax.plot([], [], "x", ms=9, mew=2.2)[0] for _ in range(4)]
            self.names[ax] = [ax.text(0, 0, "", fontsize=11, clip_on=True) for _ in range(4)]
            ax.set_xlim(*xl)
            ax.set_ylim(*yl)
            label(ax, "Re λ [1/s]", "Im λ [rad/s]", grid=False)
            ax.locator_params(nbins=4)
        self.ax_full.set_title("s-plane (grey: 747 cruise)")
        self.ax_zoom.set_title("zoom on the slow roots")
        self.t = np.linspace(0.0, _T_END, 601)
        (self.line_th,) = self.ax_th.plot(self.t, 0 * self.t, "C1", lw=2.0)
        (self.escape,) = self.ax_th.plot([], [], "o", color="C3", ms=9, clip_on=False)
        label(self.ax_th, "t [s]", "pitch attitude θ [deg]", grid=False)
        self.ax_th.set_xlim(0, _T_END)
        self.ax_th.set_title("pitch response to w(0) = 2 m/s")
        self.ax_th.locator_params(nbins=5)
        # the verdict on growth, between the response and the list of roots (never on a curve)
        self.growth = self.ax_info.text(0.0, 1.0, "", transform=self.ax_info.transAxes,
                                        va="top", fontsize=12, color="C3")
        self.info = self.ax_info.text(0.0, 0.62, "", transform=self.ax_info.transAxes,
                                      va="top", fontsize=11, family="monospace")
        # the layout sizes the panels, not their changing texts (a root's name can sit far
        # outside its axes, clipped)
        for text in (self.growth, self.info, self.escape, *self.names[self.ax_full],
                     *self.names[self.ax_zoom]):
            text.set_in_layout(False)

    def compute(self, M_w, M_u, Z_w):
        d = self.base.replace(M_w=M_w, M_u=M_u, Z_w=Z_w)
        A = modes.longitudinal_matrix(d)
        found = modes.classify_longitudinal_modes(A)
        x = modes.free_response(A, [0.0, _W0, 0.0, 0.0], self.t)
        return {"modes": found, "theta": np.degrees(x[3])}

    def draw(self, r):
        roots = [(m.name, lam) for m in r["modes"] for lam in m.eigenvalues]
        for ax in (self.ax_full, self.ax_zoom):
            for k, (name, lam) in enumerate(roots):
                self.markers[ax][k].set_data([lam.real], [lam.imag])
                self.markers[ax][k].set_color(COLOURS[name])
                text = self.names[ax][k]
                shown = lam.imag >= 0 and (ax is self.ax_zoom) == (abs(lam) < 0.12)
                text.set_text(name if shown else "")
                text.set_ha("right" if lam.real > 0 else "left")  # stays inside the axes
                text.set_position((lam.real, lam.imag + (0.08 if ax is self.ax_full else 0.006)))
        lines = []
        for m in r["modes"]:
            lam = m.eigenvalues[0]
            if m.oscillatory:
                lines.append(f"{m.name}: {lam.real:+.4f}±{lam.imag:.4f}j")
                lines.append(f"   ζ={m.damping_ratio:.3f}  T={m.period:.3g} s")
            else:
                lines.append(f"{m.name}: {lam.real:+.4f}")
        self.info.set_text("\n".join(lines))
        y = r["theta"].copy()
        beyond = np.flatnonzero(np.abs(y) > _THETA_LIMIT)
        if beyond.size:
            # drawn up to where it leaves +-20 deg, that point marked: a divergence, not the
            # flat-topped square wave that clipping would draw
            k = int(beyond[0])
            y[k + 1:] = np.nan
            self.escape.set_data([self.t[k]], [np.clip(y[k], -_THETA_LIMIT, _THETA_LIMIT)])
            self.growth.set_text(f"diverges: |θ| passes {_THETA_LIMIT:.0f}°\n"
                                 f"at t = {self.t[k]:.0f} s")
            span = _THETA_LIMIT
        else:
            self.escape.set_data([], [])
            grows = any(lam.real > 0 for m in r["modes"] for lam in m.eigenvalues)
            self.growth.set_text("a root in the right half plane: grows after 300 s"
                                 if grows else "")
            peak = float(np.max(np.abs(y)))
            span = next((v for v in _SPANS if v >= peak), _THETA_LIMIT)
        self.line_th.set_ydata(y)
        if self.ax_th.get_ylim() != (-1.1 * span, 1.1 * span):
            self.ax_th.set_ylim(-1.1 * span, 1.1 * span)

    def animated_artists(self):
        # everything that moves at an update; axes, labels and titles stay in the cached
        # background (the response's y range changes only between the few levels of _SPANS)
        return [*self.markers[self.ax_full], *self.markers[self.ax_zoom],
                *self.names[self.ax_full], *self.names[self.ax_zoom], self.info, self.line_th,
                self.escape, self.growth]
