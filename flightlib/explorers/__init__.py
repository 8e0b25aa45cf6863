"""Interactive explorers: the ipywidgets apps of the chapters, on one shared mechanism.

An explorer is a figure plus a set of controls. A subclass declares its ``controls``,
builds its axes and artists once in ``setup``, computes a result from the control values
in ``compute`` (pure: it calls flightlib and returns data) and moves the artists in
``draw``. The base class gives every explorer the same behaviour:

* ``update(**values)`` computes and redraws; if the values are outside what the model
  accepts (flightlib raises ``ValueError``/``TypeError``, or the numbers overflow) the
  figure shows the message instead of a traceback, and ``update`` returns it.
* ``widget()`` is the live app for JupyterLab (sliders driving ``update``).
* ``sweep(name, values)`` is the static stand-in for the HTML book: the same figure
  drawn at each value of one control and packed as a JavaScript animation with a
  scrubbing slider (matplotlib's ``to_jshtml``), so the page responds without a kernel.
* ``corners()`` lists control settings at the extremes and on a grid, for the tests
  that drive every explorer across its range.

The chapter explorers live in submodules named after their chapter's library module
(``flightlib.explorers.transforms``, ...). This package is a folder rather than the
single ``explorers.py`` of DESIGN.md so that each stays well under 800 lines.
"""

from __future__ import annotations

import itertools
import re
import time
from dataclasses import dataclass, field

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["Control", "Explorer", "MODEL_ERRORS", "nice_limit", "all_explorers"]

#: Exceptions that mean "these control values are outside the model", shown as a message.
#: Anything else escaping ``compute`` is a bug and propagates.
MODEL_ERRORS = (ValueError, TypeError, ArithmeticError, np.linalg.LinAlgError)


def nice_limit(value: float, floor: float = 1e-12) -> float:
    """The smallest of 1, 2, 5 times a power of ten that is >= |value| (and >= ``floor``).

    Explorers set axis limits from it, so that the limits, and hence the cached background of
    a blitted redraw, change only when the data cross one of these steps.

    Examples
    --------
    >>> nice_limit(0.37), nice_limit(-1.2), nice_limit(0.0, 1e-3)
    (0.5, 2.0, 0.001)
    """
    from .._validation import as_scalar

    value = as_scalar(value, "value")
    floor = as_scalar(floor, "floor", positive=True)
    v = max(abs(value), floor)
    exponent = np.floor(np.log10(v))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10**exponent >= v * (1 - 1e-12):
            return float(m * 10**exponent)
    return float(10 ** (exponent + 1))


@dataclass(frozen=True)
class Control:
    """One control of an explorer.

    Parameters
    ----------
    name : str
        Keyword passed to ``Explorer.compute``.
    label : str
        What the slider shows, with units, e.g. ``"ζ [-]"``.
    value : float or str
        Starting value.
    low, high : float, optional
        Range of a numeric control (for ``kind="log"``, the values themselves, not exponents).
    step : float, optional
        Slider step (numeric kinds).
    kind : {"float", "int", "log", "choice"}
        Slider type; ``"choice"`` takes ``options``.
    options : tuple
        The choices of a ``"choice"`` control.
    """

    name: str
    label: str
    value: float | int | str
    low: float | None = None
    high: float | None = None
    step: float | None = None
    kind: str = "float"
    options: tuple = field(default_factory=tuple)

    def __post_init__(self):
        from .._validation import as_choice, as_scalar

        for field_name in ("name", "label"):
            text = getattr(self, field_name)
            if not isinstance(text, str) or not text:
                raise TypeError(f"{field_name} must be a non-empty string, got {text!r:.40}")
        as_choice(self.kind, "kind", ("float", "int", "log", "choice"))
        if self.kind == "choice":
            if self.value not in self.options:
                raise ValueError(f"value {self.value!r} of control {self.name!r} is not one of "
                                 f"its options {self.options}")
            return
        low = as_scalar(self.low, "low")
        high = as_scalar(self.high, "high")
        value = as_scalar(self.value, "value")
        if not low < high:
            raise ValueError(f"control {self.name!r} needs low < high, got {low}, {high}")
        if not low <= value <= high:
            raise ValueError(f"value of control {self.name!r} must lie in [low, high] = "
                             f"[{low}, {high}], got {value}")
        if self.step is not None:
            as_scalar(self.step, "step", positive=True)
        if self.kind == "log" and low <= 0:
            raise ValueError(f"log control {self.name!r} needs low > 0, got {low}")

    def grid(self, n: int = 5) -> list:
        """``n`` values spanning the control's range, ends included (all options for a choice)."""
        if self.kind == "choice":
            return list(self.options)
        if self.kind == "log":
            return list(np.geomspace(self.low, self.high, n))
        if self.kind == "int":
            return sorted({int(round(v)) for v in np.linspace(self.low, self.high, n)})
        return list(np.linspace(self.low, self.high, n))

    def widget(self):
        """The ipywidgets control for this spec."""
        import ipywidgets as w

        style = {"description_width": "initial"}
        layout = w.Layout(width="95%")
        if self.kind == "choice":
            return w.Dropdown(options=list(self.options), value=self.value,
                              description=self.label, style=style)
        if self.kind == "int":
            return w.IntSlider(value=int(self.value), min=int(self.low), max=int(self.high),
                               step=int(self.step or 1), description=self.label,
                               continuous_update=False, style=style, layout=layout)
        if self.kind == "log":
            lo, hi = np.log10(self.low), np.log10(self.high)
            return w.FloatLogSlider(value=float(self.value), base=10, min=lo, max=hi,
                                    step=self.step or (hi - lo) / 100, description=self.label,
                                    continuous_update=False, style=style, layout=layout)
        return w.FloatSlider(value=float(self.value), min=self.low, max=self.high,
                             step=self.step or (self.high - self.low) / 100,
                             description=self.label, continuous_update=False,
                             readout_format=".3g", style=style, layout=layout)


class Explorer:
    """Base class of the chapter explorers (see the package docstring).

    Subclasses set ``controls`` (a tuple of `Control`) and ``figsize``, and implement
    ``setup(fig)``, ``compute(**values)`` and ``draw(result)``.
    """

    controls: tuple[Control, ...] = ()
    figsize: tuple[float, float] = (9.0, 5.0)
    dpi: int = 80

    def __init__(self):
        self.figure = Figure(figsize=self.figsize, dpi=self.dpi, layout="constrained")
        FigureCanvasAgg(self.figure)
        self.setup(self.figure)
        # a (blank) figure title, so that the layout reserves the room `sweep` writes in
        self._sweep_title = self.figure.suptitle(self.figure.get_suptitle() or " ", fontsize=10)
        self._message = self.figure.text(
            0.5, 0.5, "", ha="center", va="center", wrap=True, fontsize=11, zorder=100,
            bbox={"boxstyle": "round", "fc": "lightyellow", "ec": "0.5"}, visible=False)
        self.message: str | None = None
        self.update()
        # Lay the figure out once, then freeze it: constrained layout costs two thirds of a
        # redraw, and the axes of an explorer do not move between updates.
        self.figure.canvas.draw()
        self.figure.set_layout_engine("none")

    # -- to be provided by subclasses -------------------------------------------------
    def setup(self, fig: Figure) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def compute(self, **values):  # pragma: no cover - abstract
        raise NotImplementedError

    def draw(self, result) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- shared behaviour -------------------------------------------------------------
    @property
    def defaults(self) -> dict:
        """The starting value of every control."""
        return {c.name: c.value for c in self.controls}

    def update(self, **values) -> str | None:
        """Compute and redraw at ``values`` (missing ones take their defaults).

        Returns ``None`` on success, or the message shown in the figure when the values are
        outside the model.
        """
        unknown = set(values) - {c.name for c in self.controls}
        if unknown:
            raise TypeError(f"unknown control(s) {sorted(unknown)}; this explorer has "
                            f"{[c.name for c in self.controls]}")
        merged = {**self.defaults, **values}
        self.values = merged
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise", under="ignore"):
                result = self.compute(**merged)
            self.draw(result)
        except MODEL_ERRORS as exc:
            self.message = f"No result at these settings:\n{exc}"
            self._message.set_text(self.message)
            self._message.set_visible(True)
            return self.message
        self.message = None
        self._message.set_visible(False)
        return None

    def animated_artists(self) -> list:
        """Artists that change at every update (lines, markers, texts, a legend).

        Subclasses that list them get blitted redraws: while the rest of the figure (axis
        limits, labels, titles) is unchanged, ``render`` restores a cached background and draws
        only these. The default, an empty list, redraws everything every time.
        """
        return []

    def _static_key(self, dynamic) -> tuple:
        """Everything outside ``dynamic`` whose change requires a full redraw."""
        dyn = {id(a) for a in dynamic}
        key = [self.message, self.figure.get_size_inches().tobytes()]
        for ax in self.figure.axes:
            key += [ax.get_xlim(), ax.get_ylim(), ax.get_xscale(), ax.get_yscale(),
                    ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax.get_visible()]
            legend = ax.get_legend()
            if legend is not None and id(legend) not in dyn:
                key.append(tuple(t.get_text() for t in legend.get_texts()))
            key += [(t.get_text(), t.get_visible()) for t in ax.texts if id(t) not in dyn]
        key += [(t.get_text(), t.get_visible()) for t in self.figure.texts if id(t) not in dyn]
        return tuple(key)

    def render(self) -> None:
        """Draw the figure on its Agg canvas (what a redraw costs; used by the benchmarks).

        Blitted when the subclass lists its `animated_artists` and nothing else changed.
        """
        canvas = self.figure.canvas
        dynamic = [a for a in self.animated_artists() if a is not None]
        if not dynamic:
            canvas.draw()
            return
        key = self._static_key(dynamic)
        if getattr(self, "_background", None) is None or key != self._background_key:
            shown = [a.get_visible() for a in dynamic]
            for a in dynamic:
                a.set_visible(False)
            canvas.draw()
            self._background = canvas.copy_from_bbox(self.figure.bbox)
            self._background_key = key
            for a, v in zip(dynamic, shown, strict=True):
                a.set_visible(v)
        else:
            canvas.restore_region(self._background)
        for a in dynamic:
            if a.get_visible():
                (a.axes or self.figure).draw_artist(a)

    def png(self) -> bytes:
        """The figure as PNG bytes, from the canvas after a `render` (what the widget shows)."""
        import io

        from PIL import Image

        self.render()
        buf = io.BytesIO()
        Image.fromarray(np.asarray(self.figure.canvas.buffer_rgba())).save(buf, format="png",
                                                                            compress_level=1)
        return buf.getvalue()

    def timed_update(self, **values) -> float:
        """Seconds taken by ``update(**values)`` plus a full redraw."""
        t0 = time.perf_counter()
        self.update(**values)
        self.render()
        return time.perf_counter() - t0

    def corners(self, n: int = 3) -> list[dict]:
        """Control settings at every combination of ``n`` grid values per control.

        With ``n=2`` these are the corners of the control box; the default ``n=3`` adds the
        midpoints. Choice controls contribute all their options.
        """
        names = [c.name for c in self.controls]
        grids = [c.grid(n) for c in self.controls]
        return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*grids)]

    def widget(self):
        """The live app: the controls above the figure, redrawn on every change."""
        import ipywidgets as w
        from IPython.display import Image, display

        sliders = {c.name: c.widget() for c in self.controls}

        def show(**values):
            self.update(**values)
            display(Image(data=self.png(), format="png"))

        out = w.interactive_output(show, sliders)
        return w.VBox([w.VBox(list(sliders.values())), out])

    def sweep(self, name: str, values=None, *, interval_ms: int = 250, alt: str | None = None,
              **fixed):
        """A kernel-free stand-in for the widget: the figure at each of ``values`` of control
        ``name`` (default: 12 points of its range), other controls at ``fixed`` or default.

        The frame image carries a text alternative: ``alt`` (what the figure shows; by default
        one made from the panels' titles and axis labels) followed by the control's current
        value, updated as the frame changes. The slider is labelled with the control's label
        and announces its value (``aria-valuetext``) to a screen reader.

        Returns
        -------
        IPython.display.HTML
            A matplotlib JavaScript animation whose slider scrubs through the values.
        """
        import matplotlib
        from IPython.display import HTML
        from matplotlib.animation import FuncAnimation

        control = {c.name: c for c in self.controls}.get(name)
        if control is None:
            raise ValueError(f"name must be one of {[c.name for c in self.controls]}, "
                             f"got {name!r}")
        if alt is not None and (not isinstance(alt, str) or not alt.strip()):
            raise TypeError(f"alt must be a non-empty string, got {alt!r:.40}")
        frames = list(control.grid(12) if values is None else values)
        if not frames:
            raise ValueError("values must hold at least one setting")
        title = self._sweep_title
        blank = title.get_text()

        def shown(value):
            return f"{value:.3g}" if isinstance(value, (float, np.floating)) else str(value)

        def frame(value):
            self.update(**{**fixed, name: value})
            title.set_text(f"{control.label} = {shown(value)}")
            return []

        anim = FuncAnimation(self.figure, frame, frames=frames, interval=interval_ms,
                             blit=False, repeat=False)
        with matplotlib.rc_context({"animation.embed_limit": 40.0}):
            html = anim.to_jshtml(default_mode="once")
        # Detach the animation from the canvas: otherwise its first-draw callback replays
        # frame 0 at the next render, and a live widget used after a sweep snaps back to it.
        self.figure.canvas.mpl_disconnect(anim._first_draw_id)
        anim.event_source = None
        del anim
        title.set_text(blank)
        self.update(**fixed)
        # The template links Font Awesome 4 from a CDN for its button icons; a book read
        # offline cannot fetch it, and the book theme and JupyterLab ship Font Awesome.
        html = html.replace('<link rel="stylesheet"\nhref="https://maxcdn.bootstrapcdn.com/'
                            'font-awesome/4.4.0/css/font-awesome.min.css">', "")
        html = re.sub(r'<link[^>]*font-awesome[^>]*>', "", html)
        description = alt.strip() if alt is not None else _figure_description(self.figure)
        settings = [f"{control.label} = {shown(v)}" for v in frames]
        return HTML(_accessible_animation(html, description, control.label, settings))


def _plain(text: str) -> str:
    """Mathtext in a matplotlib label as plain text for a screen reader ("$\\omega$" -> "ω")."""
    greek = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "zeta": "ζ",
             "eta": "η", "theta": "θ", "lambda": "λ", "mu": "μ", "nu": "ν", "xi": "ξ", "pi": "π",
             "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ", "chi": "χ", "psi": "ψ",
             "omega": "ω", "Delta": "Δ", "Lambda": "Λ", "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
             "Sigma": "Σ", "cdots": "...", "bullet": "•", "infty": "∞", "log": "log"}
    text = re.sub(r"\\([A-Za-z]+)", lambda m: greek.get(m.group(1), m.group(1)), text)
    text = text.replace("$", "").replace("{", "").replace("}", "")
    return " ".join(text.split())


def _figure_description(figure) -> str:
    """A text alternative made from the panels of ``figure``: title, y against x label."""
    panels = []
    for ax in figure.axes:
        if not ax.get_visible():
            continue
        what = " against ".join(_plain(t) for t in (ax.get_ylabel(), ax.get_xlabel()) if t)
        heading = _plain(ax.get_title())
        text = f"{heading}: {what}" if heading and what else heading or what
        if text:
            panels.append(text)
    if not panels:
        return "Explorer figure"
    count = "one panel" if len(panels) == 1 else f"{len(panels)} panels"
    return f"Explorer figure, {count}: " + "; ".join(panels)


def _accessible_animation(html: str, description: str, label: str, settings: list[str]) -> str:
    """Give matplotlib's ``to_jshtml`` animation a text alternative and a labelled slider.

    The frame image gets ``alt`` = ``description`` plus the setting it shows, kept current by
    a small script as the frame changes; the range input gets ``aria-label`` = ``label`` and an
    ``aria-valuetext`` naming the setting.
    """
    import html as html_lib
    import json

    found = re.search(r'<img id="(_anim_img[0-9a-f]+)"', html)
    slider = re.search(r'<input id="(_anim_slider[0-9a-f]+)"', html)
    if found is None or slider is None:  # pragma: no cover - a changed matplotlib template
        raise RuntimeError("matplotlib's animation template has no frame image or slider")
    alts = [f"{description} (shown at {s}; frame {k + 1} of {len(settings)})"
            for k, s in enumerate(settings)]
    esc = html_lib.escape
    html = html.replace(found.group(0), f'{found.group(0)} alt="{esc(alts[0])}"', 1)
    html = html.replace(slider.group(0), f'{slider.group(0)} aria-label="{esc(label)}" '
                        f'aria-valuetext="{esc(settings[0])}"', 1)
    script = (
        "<script>(function() {\n"
        f"  var img = document.getElementById({json.dumps(found.group(1))});\n"
        f"  var slider = document.getElementById({json.dumps(slider.group(1))});\n"
        f"  var alts = {json.dumps(alts)};\n  var settings = {json.dumps(settings)};\n"
        "  function sync() {\n    var k = parseInt(slider.value) || 0;\n"
        "    if (k >= 0 && k < alts.length) {\n      img.alt = alts[k];\n"
        "      slider.setAttribute('aria-valuetext', settings[k]);\n    }\n  }\n"
        "  if (img && slider) {\n"
        "    new MutationObserver(sync).observe(img, {attributes: true, "
        "attributeFilter: ['src']});\n"
        "    slider.addEventListener('input', sync);\n  }\n"
        "})();</script>\n")
    return html + script


def all_explorers() -> list[type[Explorer]]:
    """Every explorer class defined in this package's chapter submodules, in module order."""
    import importlib
    import inspect
    import pkgutil

    found = []
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, Explorer) and cls is not Explorer and \
                    cls.__module__ == module.__name__:
                found.append(cls)
    return found
