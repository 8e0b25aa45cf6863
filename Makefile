# The companion's commands. Every target bootstraps .venv from environment.txt first;
# the venv is (re)installed only when it is missing or environment.txt/pyproject.toml changed.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
BUILD := build
NBDIR := $(BUILD)/nbval
CHAPTERS := $(sort $(wildcard chapters/*.md))

.PHONY: help venv book test unit nbval second-run browser lab bench lint clean

help:
	@echo "make book   execute every chapter and build the HTML book ($(BUILD)/_build/html/index.html)"
	@echo "make test   unit tests, then every chapter executed by nbval"
	@echo "make lab    JupyterLab with the chapters opening as notebooks"
	@echo "make bench  run benchmarks/ and print their figures"
	@echo "make lint   ruff over flightlib, tests and benchmarks"

venv: $(STAMP)

$(STAMP): environment.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	@touch $@

# MathJax 3 served from the book itself (the reader's browser may have no network): the parts
# of the es5 bundle that the CHTML output needs, copied from the pinned PyPI package.
MATHJAX := $(BUILD)/mathjax/es5/tex-mml-chtml.js
$(MATHJAX): $(STAMP)
	$(BIN)/python -m tests.notebooks mathjax $(BUILD)/mathjax/es5

book: $(STAMP) $(MATHJAX)
	@start=$$(date +%s); \
	$(BIN)/python -m tests.notebooks cache-guard $(BUILD)/.jupyter_cache $(BUILD)/_build && \
	$(BIN)/jupyter-book build . --config book/_config.yml --toc _toc.yml \
	    --path-output $(BUILD) -W -n --keep-going || exit $$?; \
	echo "Book: $(CURDIR)/$(BUILD)/_build/html/index.html"; \
	echo "make book took $$(( $$(date +%s) - start )) s"

# The test command: lint and unit tests, every chapter under nbval, the book, a second
# execution of every chapter, then the built book opened in headless chromium and its
# executed chapters checked (tests/test_browser.py, tests/test_executed_chapters.py).
# The stages run one after another: with two Jupyter kernels running at once, a kernel was
# seen to go idle with its client still waiting for a reply (a hang until the cell timeout).
test: $(STAMP)
	$(MAKE) --no-print-directory unit
	$(MAKE) --no-print-directory nbval
	$(MAKE) --no-print-directory book
	$(MAKE) --no-print-directory second-run
	FLIGHTLIB_SECOND_RUN=$(CURDIR)/$(BUILD)/second-run $(MAKE) --no-print-directory browser

# A second, independent execution of every chapter, for the determinism test.
second-run: $(STAMP)
	@rm -rf $(BUILD)/second-run
	FLIGHTLIB_LEDGER_DIR=$(CURDIR)/$(BUILD)/second-run/ledger \
	    $(BIN)/python -m tests.notebooks execute-all $(BUILD)/second-run $(CHAPTERS)

unit: $(STAMP)
	$(BIN)/ruff check flightlib tests benchmarks book/_ext
	MPLBACKEND=Agg $(BIN)/python -m pytest tests -m "not browser"

browser: $(STAMP)
	$(BIN)/python -m pytest tests/test_browser.py tests/test_executed_chapters.py \
	    tests/test_lab_drag.py -m browser \
	    -p no:cacheprovider

# Each chapter is converted by jupytext into $(NBDIR) and executed cell by cell by nbval.
nbval: $(STAMP)
	@rm -rf $(NBDIR) && mkdir -p $(NBDIR)
	$(BIN)/python -m tests.notebooks convert $(NBDIR) $(CHAPTERS)
	cd $(NBDIR) && ../../$(BIN)/python -m pytest --nbval-lax --nbval-current-env \
	    --nbval-cell-timeout=300 -p no:cacheprovider -o addopts="" -o filterwarnings="" \
	    --rootdir=. *.ipynb

lab: $(STAMP)
	$(BIN)/python -m tests.notebooks lab-settings $(VENV)
	$(BIN)/jupyter lab --notebook-dir=.

bench: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python benchmarks/run.py

lint: $(STAMP)
	$(BIN)/ruff check flightlib tests benchmarks book/_ext

clean:
	rm -rf $(BUILD) .jupyter_cache
