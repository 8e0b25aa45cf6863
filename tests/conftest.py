"""Shared test settings, paths and the table of contents (read once, here).

Tests take ``ROOT``, ``CHAPTERS``, ``TOC`` and ``TOC_FILES`` from this module
(``from tests.conftest import CHAPTERS``): module constants rather than fixtures, because
``pytest.mark.parametrize`` needs them when the tests are collected. The paths and the reading of
``_toc.yml`` are the book tooling's own (``book.tooling``), so tests and Makefile agree.

Hypothesis runs derandomized (the same examples on every run and machine) so that CI is
deterministic; its example database is kept out of the repository.
"""

from hypothesis import HealthCheck, settings

from book import tooling

ROOT = tooling.ROOT
CHAPTERS = tooling.chapters()
TOC = tooling.read_toc()
#: Every document of the table of contents (root first), e.g. ``"chapters/01-transforms"``.
TOC_FILES = tooling.toc_files(TOC)
BUILD = tooling.BUILD

settings.register_profile("flightlib", derandomize=True, deadline=None, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("flightlib")
