# The companion's commands. Every target bootstraps .venv from environment.txt first;
# the venv is (re)installed only when it is missing or environment.txt/pyproject.toml changed.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
BUILD := build
CHAPTERS := $(sort $(wildcard chapters/*.md))
# One BLAS thread per process (kernels, pytest workers). The library's linear algebra is on
# small matrices, where OpenBLAS's second thread only waits on the first, and on a busy
# machine waits for a core as well (benchmarks/bench_blas_threads.py measures it). The
# chapters print the same numbers either way.
export OPENBLAS_NUM_THREADS ?= 1

.PHONY: help venv book test preflight unit nbval browser lab lab-drag bench lint canonical clean

# `make help` prints every target with the text after its `##`
help: ## list every target
	@awk -F':.*## ' '/^[a-z][a-z0-9-]*:.*## / {print "make " $$1 "\t" $$2}' $(MAKEFILE_LIST) \
	    | expand -t 20

venv: $(STAMP) ## create or update .venv from environment.txt

$(STAMP): environment.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	@touch $@

# MathJax 3 served from the book itself (the reader's browser may have no network): the parts
# of the es5 bundle that the CHTML output needs, copied from the pinned PyPI package.
MATHJAX := $(BUILD)/mathjax/es5/tex-mml-chtml.js
$(MATHJAX): $(STAMP)
	$(BIN)/python -m book.tooling mathjax $(BUILD)/mathjax/es5

book: $(STAMP) $(MATHJAX) ## execute every chapter, build the HTML book (build/_build/html)
	@start=$$(date +%s); \
	$(BIN)/python -m book.tooling cache-guard $(BUILD)/.jupyter_cache $(BUILD)/_build && \
	$(BIN)/jupyter-book build . --config book/_config.yml --toc _toc.yml \
	    --path-output $(BUILD) -W -n --keep-going || exit $$?; \
	echo "Book: $(CURDIR)/$(BUILD)/_build/html/index.html"; \
	echo "make book took $$(( $$(date +%s) - start )) s"

# The test command, in stages. Each chapter is executed twice: once by the book build, once by
# nbval, which compares every output with the book's (the determinism test).
#   preflight  what the machine needs besides the venv (Chromium), before anything is spent
#   lint       ruff over the library, tests, benchmarks, book tooling and the chapters' code cells
#   unit       pytest: everything that needs no built book
#   book       the book build, executing every chapter (jupyter-cache keeps it between runs)
#   nbval      every chapter executed again by nbval, outputs compared with the book's
#   browser    tests of the built book: its executed notebooks, then the pages in Chromium
# Stages run side by side in pairs: the book build (one kernel at a time, then Sphinx) beside the
# unit tests and then lint, and nbval (one kernel) beside the browser stage (Chromium); each
# pair's output is printed whole when it ends (-O). The unit tests run in one pytest process
# here, so that a pair keeps two busy processes on two cores (`make unit` alone uses two
# xdist workers; `make bench` times both). No pair runs two Jupyter kernels at once: unit and
# browser start none, and two kernels at once were seen to hang.
test: preflight $(STAMP) ## lint, unit tests, the book, nbval against the book, browser tests
	$(MAKE) --no-print-directory -j2 -O book unit lint UNIT_WORKERS=-n0
	$(MAKE) --no-print-directory -j2 -O nbval browser

# stdlib only, so it runs with the system python before the venv is made
preflight: ## is what make test needs besides the venv (Chromium) installed?
	@$(PYTHON) -m book.tooling preflight

# No test here starts a kernel, so two pytest-xdist workers may share them out (a module stays
# on one worker, so module fixtures such as the Jupyter server and the wheel are made once);
# make test runs them in one process beside the book build (UNIT_WORKERS=-n0, above).
UNIT_WORKERS ?= -n 2 --dist loadfile
unit: $(STAMP) ## the tests that need no built book
	MPLBACKEND=Agg $(BIN)/python -m pytest tests -m "not browser and not book and not pdf and not lab" $(UNIT_WORKERS)

# only the test modules that have such tests are collected (collecting all takes seconds)
BOOK_TESTS = $(shell grep -l -E "mark\.(book|browser)\b" tests/test_*.py)
browser: $(STAMP) ## tests of the built book: executed notebooks, pages in Chromium
	$(BIN)/python -m pytest $(BOOK_TESTS) -m "book or browser" -p no:cacheprovider

# After `make book`: the book's executed notebooks are copied to $(BUILD)/nbval, executed again by nbval
# and every output compared (sanitized by book/nbval-sanitize.cfg; see book/tooling.py).
nbval: $(STAMP) ## execute every chapter again, compare its outputs with the book
	$(BIN)/python -m book.tooling compare $(CHAPTERS)

# The explorers dragged in a real JupyterLab (tests/test_lab_drag.py, through book/lab_drag.py):
# every explorer shows frames during a drag and settles on the released value; and two chapters
# read in Lab as the book renders them (tests/test_lab_render.py). It runs each chapter a third
# time (in Lab's kernels), so it is a stage of its own, run by CI after make test; `make bench`
# prints the drag's speed figures.
lab-drag: $(STAMP) ## in a real JupyterLab: drag every explorer, read two chapters
	$(BIN)/python -m pytest tests/test_lab_drag.py tests/test_lab_render.py -m lab -p no:cacheprovider

# binder/postBuild, as repo2docker runs it: Lab opens the chapters as notebooks, and the venv's
# python3 kernel spec carries OPENBLAS_NUM_THREADS=1 (a kernel Lab starts gets it from there)
lab: $(STAMP) ## JupyterLab with the chapters opening as notebooks
	$(BIN)/python binder/postBuild
	$(BIN)/jupyter lab --notebook-dir=.

bench: $(STAMP) ## run benchmarks/ and print their figures
	MPLBACKEND=Agg $(BIN)/python benchmarks/run.py

# ruff over the Python and over each chapter's code cells (jupytext copies in $(BUILD)/lint)
lint: $(STAMP) ## ruff over the Python and the chapters' code cells
	$(BIN)/ruff check flightlib tests benchmarks book classroom
	$(BIN)/python -m book.tooling lint $(CHAPTERS)

canonical: $(STAMP) ## rewrite the chapters in jupytext's canonical form
	$(BIN)/python -m book.tooling canonical $(CHAPTERS)

clean: ## remove build/ (the book, caches, ledger, handouts)
	rm -rf $(BUILD)

# ---- Teaching with it (README): the student edition and a classroom on a real JupyterHub ----
STUDENT := $(BUILD)/student
CLASSROOM := $(BUILD)/classroom
CLASSROOM_VENV := $(CLASSROOM)/venv
CHP := $(CLASSROOM)/node_modules/.bin/configurable-http-proxy
STUDENTS ?= 8
CLASSROOM_CHAPTER ?= 01-transforms

.PHONY: student student-check grade grade-check classroom

# Every chapter as a handout to hand in, in $(STUDENT)/NN-name.ipynb, with $(STUDENT)/answers.json
# (the answers check_answer compares with, from the book build's ledger: run `make book` first;
# a missing or stale ledger stops here), released by nbgrader from the course $(GRADING) (the
# lecturer's: source notebooks with the hidden tests, gradebook), and executed top to bottom,
# each in a fresh kernel in $(STUDENT), so that its figures are there before a student runs it.
GRADING := $(BUILD)/grading
student: $(STAMP) ## the student handouts, build/student/NN-name.ipynb (after make book)
	@rm -rf $(STUDENT)
	$(BIN)/python -m classroom.student --ledger $(BUILD)/ledger --course $(GRADING) \
	    $(STUDENT) $(CHAPTERS)

# The executed handouts tested (tests/test_student.py: no error, no answer given away, each
# answered with its solutions' code gets "right"), then the grading test (grade-check).
student-check: student ## test the executed handouts and the grading
	FLIGHTLIB_STUDENT_EXECUTED=$(CURDIR)/$(STUDENT) FLIGHTLIB_CLASSROOM_TESTS=1 MPLBACKEND=Agg \
	    $(BIN)/python -m pytest tests/test_student.py tests/test_grading.py -m "not book" \
	    -p no:cacheprovider -q

# A lecturer's grading: every handout in $(SUBMISSIONS)/<student>/NN-name.ipynb autograded by
# nbgrader against $(GRADING) (offline, local kernels), the scores per student and exercise in
# $(SCORES). The release it grades against is the last `make student`'s.
SUBMISSIONS ?= submissions
SCORES ?= scores.csv
grade: $(STAMP) ## grade handed-in handouts: make grade SUBMISSIONS=dir [SCORES=scores.csv]
	$(BIN)/python -m classroom.grade $(SUBMISSIONS) --out $(SCORES) --course $(GRADING)

# The classroom's own test on a made-up chapter (tests/test_grading.py): its answers, its handout,
# and the grading of four made-up submissions; needs no built book (about a minute of kernels).
grade-check: $(STAMP) ## test answers and grading on a made-up chapter
	FLIGHTLIB_CLASSROOM_TESTS=1 MPLBACKEND=Agg \
	    $(BIN)/python -m pytest tests/test_grading.py -p no:cacheprovider -q

# The hub's environment: the reader's image plus JupyterHub (classroom/requirements.txt, the
# lock of classroom/requirements.in), with postBuild's Lab and kernel settings, as a hub built
# from binder/ would have them.
$(CLASSROOM_VENV)/.installed: pyproject.toml classroom/requirements.txt binder/postBuild
	@test -x $(CLASSROOM_VENV)/bin/python || $(PYTHON) -m venv $(CLASSROOM_VENV)
	$(CLASSROOM_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(CLASSROOM_VENV)/bin/python -m pip install --quiet -r classroom/requirements.txt
	$(CLASSROOM_VENV)/bin/python binder/postBuild
	@touch $@

# The proxy from the npm registry, at the version of classroom/package-lock.json.
$(CHP): classroom/package.json classroom/package-lock.json
	@mkdir -p $(CLASSROOM)
	cp classroom/package.json classroom/package-lock.json $(CLASSROOM)/
	cd $(CLASSROOM) && npm ci --no-audit --no-fund --loglevel=error
	@touch $@

# A benchmark, not a test: a JupyterHub on loopback and STUDENTS students at once, each pulling
# the chapters with nbgitpuller and running CLASSROOM_CHAPTER in a kernel of their own.
# The last run's hub log, homes and database stay in $(CLASSROOM)/run for a look afterwards.
classroom: $(CLASSROOM_VENV)/.installed $(CHP) ## benchmark: STUDENTS on a real JupyterHub
	@rm -rf $(CLASSROOM)/run
	$(CLASSROOM_VENV)/bin/python benchmarks/classroom.py --students $(STUDENTS) \
	    --chapter $(CLASSROOM_CHAPTER) --proxy $(CHP) --workdir $(CLASSROOM)/run

# ---- The reader's targets: the book as one PDF, accessibility, binary wheels ----------------
# `make pdf`: the single-page build of the book (the same execution cache as `make book`, so
# nothing is executed twice), printed by chromium as two editions in $(PDF_DIR) (book/pdf.py):
# the student's, without the solutions, and the lecturer's, with each chapter's solutions in
# an appendix; both are copied into the HTML book ($(HTML_PDF), which its front page links),
# then checked with poppler (tests/test_pdf.py). `make a11y`: axe-core over every page
# of the built HTML book, figures' text alternatives, MathJax's assistive MathML
# (tests/test_accessibility.py; run `make book` first). `make wheels-check`: every pin of both
# locks has a binary wheel for CPython 3.11, 3.12 and 3.13 (asks PyPI; slow).
SINGLEHTML := $(BUILD)/_build/singlehtml
PDF_DIR := $(BUILD)/pdf
PDFS := $(PDF_DIR)/flightlib-student.pdf $(PDF_DIR)/flightlib-lecturer.pdf
HTML_PDF := $(BUILD)/_build/html/pdf
# 3.11.7: several pins need Python >= 3.11.5, and pip reads a bare "3.11" as 3.11.0
WHEEL_PYTHONS := 3.11.7 3.12 3.13

.PHONY: pdf a11y wheels-check lock

# The two locks, each resolved by uv from the declared dependencies (pyproject.toml,
# requirements/*.in) for every CPython from $(LOCK_PYTHON) on (--universal: one set of pins,
# with markers where a platform or a Python needs another), and each checked for binary
# wheels on $(WHEEL_PYTHONS) by `make wheels-check`:
#   environment.txt          building and testing (make, CI): requirements/dev.in
#   requirements/reader.txt  a reader's or a student's image (binder/): requirements/reader.in,
#                            held to the pins of environment.txt
#   classroom/requirements.txt  the classroom hub: the reader's image plus JupyterHub
# Pins already in a lock are kept unless its inputs need others; `make lock UPGRADE=--upgrade`
# moves every pin to the newest release.
LOCK_PYTHON := 3.11
UPGRADE ?=
LOCK := $(BIN)/uv pip compile --universal --python-version $(LOCK_PYTHON) $(UPGRADE) --quiet \
	--custom-compile-command "make lock (uv pip compile --universal: CPython $(LOCK_PYTHON) and later)"
lock: $(STAMP) ## regenerate environment.txt and requirements/reader.txt from their inputs
	$(LOCK) requirements/dev.in -o environment.txt
	@mkdir -p $(BUILD)/lock && grep -v '^-e ' environment.txt > $(BUILD)/lock/dev-pins.txt
	$(LOCK) --no-annotate requirements/reader.in -c $(BUILD)/lock/dev-pins.txt \
	    -o requirements/reader.txt
	@grep -v '^-e ' requirements/reader.txt > $(BUILD)/lock/reader-pins.txt
	$(LOCK) --no-annotate classroom/requirements.in -c $(BUILD)/lock/reader-pins.txt \
	    -o classroom/requirements.txt

pdf: $(STAMP) $(MATHJAX) ## the student's and the lecturer's PDF, build/pdf/, and their test
	$(BIN)/python -m book.tooling cache-guard $(BUILD)/.jupyter_cache $(BUILD)/_build
	$(BIN)/jupyter-book build . --config book/_config.yml --toc _toc.yml \
	    --path-output $(BUILD) --builder singlehtml -W -n --keep-going
	$(BIN)/python -m book.pdf $(SINGLEHTML) $(PDF_DIR)
	@mkdir -p $(HTML_PDF) && cp $(PDFS) $(HTML_PDF)/
	$(BIN)/python -m pytest tests/test_pdf.py -m pdf -p no:cacheprovider
	@for pdf in $(PDFS); do \
	  echo "PDF: $(CURDIR)/$$pdf, $$(pdfinfo $$pdf | awk '/^Pages:/ {print $$2}') pages"; done

a11y: $(STAMP) ## axe-core over every page of the built book
	$(BIN)/python -m pytest tests/test_accessibility.py -m browser -p no:cacheprovider

wheels-check: $(STAMP) ## every pin resolves to a binary wheel on 3.11-3.13
	@mkdir -p $(BUILD)
	@for lock in environment.txt requirements/reader.txt; do \
	  grep -v '^-e ' $$lock > $(BUILD)/requirements-wheels.txt; \
	  for version in $(WHEEL_PYTHONS); do \
	    rm -rf $(BUILD)/wheels-check; \
	    $(BIN)/python -m pip install --quiet --dry-run --only-binary=:all: \
	        --python-version $$version --implementation cp --ignore-installed \
	        --target $(BUILD)/wheels-check -r $(BUILD)/requirements-wheels.txt || exit $$?; \
	    echo "CPython $$version: every pin of $$lock resolves to a binary wheel"; \
	  done; \
	done
