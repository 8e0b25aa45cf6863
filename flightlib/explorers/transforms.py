"""Chapter 1 explorer: move poles and a zero, watch the response and its partial fractions."""

from __future__ import annotations

import numpy as np

from .. import transforms
from ..plotting import label, mark_unstable_region, splane
from . import Control, Explorer

__all__ = ["PoleZeroExplorer"]

_MAX_TERMS = 4  # a pair, a real pole and the origin (step) need at most 3; one spare


class PoleZeroExplorer(Explorer):
    r"""The Heaviside expansion made visible.

    The transform is

    .. math:: \bar x(s) = \frac{s - z}{(s - p)\,[(s - \sigma)^2 + \omega^2]}
              \times \begin{cases} 1 & \text{impulse} \\ 1/s & \text{step} \end{cases}

    Its inverse, by `flightlib.transforms.partial_fractions`, is drawn with the real time
    function of each root (a conjugate pair counts as one), so the reader sees each pole's
    share of the response; when the pair merges on the real axis (omega = 0) or meets the
    real pole, the expansion switches to the repeated-root form (Etkin (2.5,7)). The final
    value theorem's verdict is printed beside it.
    """

    controls = (
        Control("sigma", "pair: Re [1/s]", -0.5, -3.0, 0.5, 0.05),
        Control("omega", "pair: Im [rad/s]", 2.0, 0.0, 4.0, 0.05),
        Control("p", "real pole [1/s]", -1.5, -4.0, 0.5, 0.05),
        Control("z", "zero [1/s]", -3.0, -4.0, 2.0, 0.05),
        Control("response", "input", "impulse", kind="choice", options=("impulse", "step")),
    )
    figsize = (Explorer.WIDTH, 4.6)

    def setup(self, fig):
        self.ax_s, self.ax_t = fig.subplots(1, 2, width_ratios=[1, 1.7])
        mark_unstable_region(self.ax_s)
        self.poles, self.zeros = splane(self.ax_s, [], [])
        self.ax_s.set_xlim(-4.5, 1.0)
        self.ax_s.set_ylim(-4.5, 4.5)
        self.ax_s.set_title("s-plane")
        self.t = np.linspace(0.0, 10.0, 301)
        (self.total,) = self.ax_t.plot(self.t, 0 * self.t, "k", lw=2.2, label="x(t)")
        self.terms = [self.ax_t.plot(self.t, 0 * self.t, lw=1.2, ls="--")[0]
                      for _ in range(_MAX_TERMS)]
        label(self.ax_t, "t [s]", "x(t) / max |x|", "inverse transform and its partial fractions")
        self.ax_t.set_ylim(-1.08, 1.08)
        self.info = self.strip_text(2)

    def compute(self, sigma, omega, p, z, response):
        num = np.array([1.0, -z])
        den = np.poly([p, sigma + 1j * omega, sigma - 1j * omega]).real
        if response == "step":
            den = np.append(den, 0.0)
        expansion = transforms.partial_fractions(num, den)
        terms = expansion.real_terms(self.t)
        total = np.sum([x for _, x in terms], axis=0)
        # Everything is drawn divided by the largest |value| of the response and its terms, so
        # the axes never change and every update is a blitted redraw; the scale is printed.
        scale = float(np.max(np.abs(np.concatenate([total] + [x for _, x in terms]))))
        # the theorem needs at most a simple pole at s = 0 once common factors of s cancel:
        # counted from the coefficients (trailing zeros), as final_value counts them
        def trailing_zeros(c):
            return len(c) - len(np.trim_zeros(c, "b"))

        at_origin = trailing_zeros(den) - min(trailing_zeros(num), trailing_zeros(den))
        if at_origin > 1:
            verdict = "final value theorem does not apply (double pole at 0)"
        else:
            try:
                verdict = f"final value theorem: x(inf) = {transforms.final_value(num, den):.4g}"
            except ValueError:
                verdict = "final value theorem does not apply (a pole on the axis or in RHP)"
        poles = np.concatenate([[p, sigma + 1j * omega, sigma - 1j * omega],
                                [0.0] if response == "step" else []])
        return {"poles": poles, "zero": z, "terms": terms, "total": total, "verdict": verdict,
                "scale": scale if scale > 0 else 1.0,
                "x0": transforms.initial_value(num, den)}

    def animated_artists(self):
        return [self.poles, self.zeros, self.total, *self.terms, self.info,
                getattr(self, "legend", None)]

    def draw(self, r):
        self.poles.set_data(r["poles"].real, r["poles"].imag)
        self.zeros.set_data([r["zero"]], [0.0])
        self.total.set_ydata(r["total"] / r["scale"])
        for line, term in zip(self.terms, r["terms"] + [None] * _MAX_TERMS, strict=False):
            if term is None:
                line.set_visible(False)
                line.set_label("_hidden")
                continue
            name, values = term
            line.set_visible(True)
            line.set_ydata(values / r["scale"])
            line.set_label(name)
        # outside the axes, right of the curves: a legend box never covers one; made again
        # only when the curves it lists change (making one costs as much as drawing the
        # curves), its texts set in place when only their names do (the pair's name holds
        # its root, which moves at every frame of a drag)
        shown = [line for line in [self.total, *self.terms] if line.get_visible()]
        entries = tuple(id(line) for line in shown)
        if getattr(self, "_legend_entries", None) != entries:
            self.legend = self.ax_t.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0),
                                           borderaxespad=0.0, fontsize=11)
            self._legend_entries = entries
        else:
            for text, line in zip(self.legend.get_texts(), shown, strict=True):
                text.set_text(line.get_label())
        self.info.set_text(f"max |x| = {r['scale']:.3g}   x(0+) = {r['x0']:.3g}\n"
                           f"{r['verdict']}")
