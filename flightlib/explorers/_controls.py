"""An explorer's controls: what a slider or a menu sets, its range and its ipywidgets form."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Control"]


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
                               continuous_update=True, style=style, layout=layout)
        if self.kind == "log":
            lo, hi = np.log10(self.low), np.log10(self.high)
            return w.FloatLogSlider(value=float(self.value), base=10, min=lo, max=hi,
                                    step=self.step or (hi - lo) / 100, description=self.label,
                                    continuous_update=True, style=style, layout=layout)
        return w.FloatSlider(value=float(self.value), min=self.low, max=self.high,
                             step=self.step or (self.high - self.low) / 100,
                             description=self.label, continuous_update=True,
                             readout_format=".3g", style=style, layout=layout)
