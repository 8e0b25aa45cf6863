"""Constants and helpers the tests share: paths, the chapters, the table of contents.

Module constants rather than fixtures, because ``pytest.mark.parametrize`` needs them when the
tests are collected (``from tests.helpers import CHAPTERS``). The paths and the reading of
``_toc.yml`` are the book tooling's own (``book.tooling``), so tests and Makefile agree.
"""

import importlib.util
import os
import sys
from pathlib import Path

import numpy as np

from book import tooling

ROOT = tooling.ROOT
CHAPTERS = tooling.chapters()
TOC = tooling.read_toc()
#: Every document of the table of contents (root first), e.g. ``"chapters/01-transforms"``.
TOC_FILES = tooling.toc_files(TOC)
BUILD = tooling.BUILD
#: The built HTML book the browser tests read (``make book`` writes it).
HTML = Path(os.environ.get("FLIGHTLIB_BOOK_HTML", BUILD / "_build" / "html"))
#: The pages of the table of contents (root and chapters; sections are parts of their pages).
PAGES = [TOC["root"], *(entry["file"] for part in TOC.get("parts", [])
                        for entry in part.get("chapters", []))]
#: How long a page may take to load and typeset: a long chapter on a loaded two-core machine
#: is allowed three minutes.
PAGE_TIMEOUT_MS = 180_000

#: Chapter 6's altitude grid [km] (0.1 km) and its interior, where the report's statistics hold
#: ("end points poorly matched"); with the ``wind_truth`` fixture, shared by the wind-model
#: tests.
WIND_H = np.linspace(0.0, 20.0, 201)
WIND_INTERIOR = (WIND_H >= 2.0) & (WIND_H <= 18.0)


def load_benchmark(name: str):
    """The script ``benchmarks/<name>.py`` as a module (benchmarks/ is a folder of scripts,
    not a package). It is registered in ``sys.modules`` while it loads, as dataclasses need."""
    spec = importlib.util.spec_from_file_location(f"benchmarks_{name}",
                                                  ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module
