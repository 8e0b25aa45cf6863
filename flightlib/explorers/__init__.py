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
(``flightlib.explorers.transforms``, ...). What they share is in the private modules, one
concept each: ``_controls`` (`Control`), ``_base`` (`Explorer`, blitting, the static sweep),
``_live`` (`LiveFigure`, the widget's figure, and its `FrameStats`), ``_glyphs`` (the glyph
cache, the one user of private matplotlib API) and ``_accessibility`` (the sweep's text
alternatives); this package re-exports the public names.

A frame of a drag should cost the kernel a few milliseconds of CPU: on a two-core machine the
browser needs the other core meanwhile. Two rules follow. Run the kernel with one BLAS thread
(``OPENBLAS_NUM_THREADS=1``, which the Makefile exports and ``binder/postBuild`` writes into the
``python3`` kernel spec): OpenBLAS's second thread only waits on the first in the small
products of a frame, and waits for a core on a busy machine (``benchmarks/bench_blas_threads
.py``); a kernel started without it stays fast where ``compute`` writes its per-frame sums as
``np.einsum``, as the propeller explorer does. And keep what does not change in static texts,
which the blitted background holds, and animate only the numbers: matplotlib lays a changed
string out glyph by glyph.
"""

from __future__ import annotations

from ._base import MODEL_ERRORS, Explorer, nice_limit
from ._controls import Control
from ._live import FrameStats, LiveFigure  # noqa: F401  (the widget's machinery, for tests)

__all__ = ["Control", "Explorer", "MODEL_ERRORS", "nice_limit", "all_explorers"]


def all_explorers() -> list[type[Explorer]]:
    """Every explorer class defined in this package's chapter submodules, in module order."""
    import importlib
    import inspect
    import pkgutil

    found = []
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_"):   # the shared machinery, not a chapter's explorer
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, Explorer) and cls is not Explorer and \
                    cls.__module__ == module.__name__:
                found.append(cls)
    return found
