# Jupyter Book 1 configuration. Build with `make book`, which runs
#   jupyter-book build . --config book/_config.yml --toc _toc.yml -W -n --keep-going
title: "Flight in a Turbulent Atmosphere: an interactive companion"
author: The flightlib authors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [".venv", "build", "_build", "README.md", "CONTRIBUTING.md", "**/.ipynb_checkpoints", "tests", "benchmarks", ".pytest_cache", ".hypothesis", ".ruff_cache", ".git"]

execute:
  execute_notebooks: cache
  cache: build/.jupyter_cache
  timeout: 300
  allow_errors: false
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - html_image
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  favicon: book/favicon.png
  use_repository_button: false
  home_page_in_navbar: true

# Launching a chapter live (README, "Teaching with it"). The two settings a fork or a
# department changes: `repository: url` (this repository's public git address; Binder builds
# its image from binder/ there and nbgitpuller clones it onto the hub) and
# `launch_buttons: jupyterhub_url` (the hub the JupyterHub button sends readers to;
# http://localhost:8000 is a hub started on the reader's own machine). Each page's rocket
# menu links to Binder and to the hub (an nbgitpuller link) with the chapter's path, and
# "Live Code" turns its cells into Thebe cells on a Binder kernel; Thebe's JavaScript is
# fetched only when that button is clicked, so the book still loads nothing off the machine.
repository:
  url: https://github.com/flightlib/turbulent-flight-companion
  branch: main
  path_to_book: ""
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: https://mybinder.org
  jupyterhub_url: http://localhost:8000
  thebe: true

latex:
  latex_documents:
    targetname: book.tex

sphinx:
  recursive_update: true
  extra_extensions:
    - sphinx_exercise
  local_extensions:
    flightlib_ledger: _ext
    # accessibility fixes (bibliography list roles) and the print style sheet (make pdf)
    flightlib_a11y: _ext
  config:
    html_context:
      default_mode: light
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    nb_execution_show_tb: true
    # the HTML has no kernel: the explorers' static sweeps stand in for the widgets, so the
    # ipywidgets JavaScript (from a CDN) is not loaded
    nb_ipywidgets_js: {}
    # false: with merging on, myst-nb 1.4 leaves a duplicate of the last stream chunk in the
    # executed notebook it saves, which the determinism test reads
    nb_merge_streams: false
    numfig: true
    math_numfig: false
    # MathJax ships with the book (see the Makefile), so pages render math offline
    html_static_path: ["build/mathjax"]
    mathjax_path: es5/tex-mml-chtml.js
    # Markdown that a cell displays (IPython.display.Markdown) is parsed as MyST, with the
    # book's extensions: its tables become tables and its $...$ typeset math (the default,
    # CommonMark, leaves both as raw text, which screen readers and the PDF then show)
    nb_render_markdown_format: myst
    # Accessibility: MathJax 3 puts a hidden MathML copy of every equation beside its
    # rendering (assistive-mml, on by default; said here so that it stays on), which screen
    # readers read out; the a11y menu (right click on an equation) keeps it switchable.
    mathjax3_config:
      options:
        menuOptions:
          settings:
            assistiveMml: true
