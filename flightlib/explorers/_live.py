"""The live figure of an explorer in JupyterLab: an image widget redrawn as its sliders move."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ._base import Explorer

__all__ = ["FrameStats", "LiveFigure"]


def _running_loop():
    """The event loop running this code (the kernel's, inside a comm handler), or None."""
    import asyncio

    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


def _shown(value) -> str:
    """A control value as the live figure's caption writes it (12 significant digits)."""
    if isinstance(value, (float, np.floating)):
        return format(float(value), ".12g")
    return str(value)


@dataclass
class FrameStats:
    """What a live figure has done: the tests and the drag benchmark read it.

    Attributes
    ----------
    frames : int
        Frames sent so far (JPEG drafts and PNG full frames).
    changes : int
        Slider changes received so far.
    cpu_s : list of float
        CPU seconds of each frame (compute, draw and encoding).
    draft_cpu_s : list of float
        The same for the drafts alone (the frames drawn while the sliders move).
    draft_wall_s : list of float
        Wall-clock seconds of each draft, from the change to the frame handed to the comm.
    wait_s : list of float
        Wall-clock seconds from each draft handed to the comm to the next change, while the
        sliders move (the round trip through the page: the kernel is free meanwhile).
    draft_split_s : list of tuple
        CPU seconds of each draft in its three parts: ``update`` (compute and draw), the
        image (the blitted render and its JPEG) and the message (the widget's state sent
        to the page).
    """

    frames: int = 0
    changes: int = 0
    cpu_s: list = field(default_factory=list)
    draft_cpu_s: list = field(default_factory=list)
    draft_wall_s: list = field(default_factory=list)
    wait_s: list = field(default_factory=list)
    draft_split_s: list = field(default_factory=list)


class LiveFigure:
    """The figure of a live explorer, redrawn as its sliders move, never behind them.

    The page keeps the kernel fed with the newest value only: ipywidgets' ``WidgetModel``
    keeps at most one update of a slider in flight, and sends the next one (the newest value,
    older ones merged away) only when the kernel reports idle after handling it. The kernel
    reports idle only when the comm handler returns, so a change is drawn at once, inside the
    handler: while a frame is drawn the newest value waits in the page, where newer values
    replace it, rather than in the kernel's queue, where it would go stale. The next frame
    therefore always shows the newest value the page had when the kernel became free, with no
    fixed delay and no queue of old frames.

    Changes that arrive in one turn of the kernel's event loop (several sliders set by code in
    a cell, or messages that queued while a frame was drawn) are coalesced: the first is
    drawn at once, the rest only record the newest values and schedule one redraw on the
    event loop (``call_soon``), which draws the newest; stale ones are never drawn.

    A redraw while the sliders move is a draft: ``explorer.drafting`` is True (an explorer
    may then compute on a coarser grid or leave out a readout), the figure is blitted
    (`Explorer.render`) and sent as a JPEG (`Explorer.jpeg`: a third of a PNG's encoding
    time). When no change has come for `settle_s` seconds, the same values are drawn again in
    full, with a full ``canvas.draw()``: the pixels of the static `Explorer.sweep` frame at
    those values. Outside an event loop (a plain script, the tests) every change is drawn in
    full at once.

    Parameters
    ----------
    explorer : Explorer
        The explorer to draw.
    sliders : dict
        Control name -> ipywidgets control; their ``value`` traits are observed.

    Attributes
    ----------
    image : ipywidgets.Image
        The figure, as a ``data:`` URL (``format="url"``, the value ``data:image/jpeg;base64,``
        or ``data:image/png;base64,`` and the encoded bytes; `picture` decodes it): the page
        decodes such an image in place, where the default, a Blob URL, goes through the
        browser's blob registry first. Besides ``flightlib-live-figure``, its ``<img>``
        carries the class ``flightlib-shows:`` + the URL-quoted `shown`, set in the same
        message as the pixels, so that a page can tell which values an image shows. An
        image widget rather than ipympl's canvas because its frames come sooner and more
        often in a drag (``benchmarks/bench_ipympl.py`` measures both).
    shown : str
        The control values of the current image, ``caption(values)``.
    stats : FrameStats
        What the figure has done so far: frames, changes and the costs of each frame, for
        the tests and the drag benchmark.
    """

    #: Seconds without a change after which a draft is redrawn in full (the rest delay).
    settle_s = 0.25

    def __init__(self, explorer: Explorer, sliders: dict):
        import ipywidgets as w

        if not isinstance(explorer, Explorer):
            raise TypeError(f"explorer must be an Explorer, got {type(explorer).__name__}")
        self.explorer = explorer
        self.sliders = dict(sliders)
        unknown = set(self.sliders) - {c.name for c in explorer.controls}
        if unknown:
            raise ValueError(f"sliders name unknown controls {sorted(unknown)}")
        self.stats = FrameStats()
        self._sent_at = None          # perf_counter when the last draft was handed over
        self._scheduled = False      # a redraw is scheduled on the event loop
        self._drew_this_turn = False  # a draft was drawn in this turn of the event loop
        self._settle_timer = None
        self._draft_shown = False
        self.latest = self._values()
        width, height = explorer.figure.canvas.get_width_height()
        self.image = w.Image(format="url", width=width, height=height,
                             layout=w.Layout(max_width="100%", height="auto"))
        self._send(draft=False)
        for slider in self.sliders.values():
            slider.observe(self._changed, names="value")

    def _values(self) -> dict:
        return {name: slider.value for name, slider in self.sliders.items()}

    @property
    def picture(self) -> tuple[str, bytes]:
        """The current image: its format (``"jpeg"`` for a draft, ``"png"`` at rest) and its
        encoded bytes, decoded from `image`'s data URL."""
        import base64

        head, _, data = bytes(self.image.value).partition(b";base64,")
        return head.removeprefix(b"data:image/").decode(), base64.b64decode(data)

    def caption(self, values: dict) -> str:
        """What the image at ``values`` shows: ``"label = value; ..."`` for every control, in
        the order of ``explorer.controls``, floats to 12 significant digits."""
        merged = {**self.explorer.defaults, **values}
        return "; ".join(f"{c.label} = {_shown(merged[c.name])}" for c in self.explorer.controls)

    def _changed(self, change) -> None:
        if self._sent_at is not None and self._draft_shown:
            self.stats.wait_s.append(time.perf_counter() - self._sent_at)
            self._sent_at = None
        self.latest = self._values()
        self.stats.changes += 1
        if self._scheduled:
            return                   # the pending redraw will draw these values
        loop = _running_loop()
        if loop is None:
            self._send(draft=False)
            return
        if self._drew_this_turn:     # a burst: one more redraw, of the newest values
            self._scheduled = True
            loop.call_soon(self._redraw, loop)
            return
        self._redraw(loop)           # at once: the kernel stays busy until the frame is out

    def _new_turn(self) -> None:
        self._drew_this_turn = False

    def _redraw(self, loop) -> None:
        self._scheduled = False
        self._send(draft=True)
        self._drew_this_turn = True
        loop.call_soon(self._new_turn)
        if self._settle_timer is not None:
            self._settle_timer.cancel()
        self._settle_timer = loop.call_later(self.settle_s, self._settle)

    def _settle(self) -> None:
        self._settle_timer = None
        if not self._scheduled and self._draft_shown:
            self._send(draft=False)

    def _send(self, draft: bool) -> None:
        c0, w0 = time.process_time(), time.perf_counter()
        values = dict(self.latest)
        explorer = self.explorer
        explorer.drafting = draft
        try:
            explorer.update(**values)
            c1 = time.process_time()
            image = explorer.jpeg() if draft else explorer.png(full=True)
            c2 = time.process_time()
        finally:
            explorer.drafting = False
        import base64
        from urllib.parse import quote

        self.shown = self.caption(values)
        url = b"data:image/%s;base64,%s" % (b"jpeg" if draft else b"png",
                                            base64.b64encode(image))
        with self.image.hold_sync():  # one message: the pixels and what they show
            self.image.value = url
            self.image._dom_classes = ("flightlib-live-figure",
                                       "flightlib-shows:" + quote(self.shown, safe=""))
        self._draft_shown = draft
        stats = self.stats
        stats.frames += 1
        stats.cpu_s.append(time.process_time() - c0)
        if draft:
            stats.draft_cpu_s.append(stats.cpu_s[-1])
            stats.draft_split_s.append((c1 - c0, c2 - c1, stats.cpu_s[-1] - (c2 - c0)))
            self._sent_at = time.perf_counter()
            stats.draft_wall_s.append(self._sent_at - w0)
