# CI for this repository and for every fork of it: .ci/run (the README's test command, plus
# the PDF and the accessibility checks) on Python 3.11, 3.12 and 3.13; on a push to main, the
# built HTML book (with the PDF beside it) is published to the repository's GitHub Pages.
# A fork publishes its own book once Settings > Pages > Source is set to "GitHub Actions".
name: CI

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: ci-${{ github.workflow }}-${{ github.ref }}
  cancel-in-progress: true

jobs:
  test:
    name: test (Python ${{ matrix.python }})
    runs-on: ubuntu-24.04
    timeout-minutes: 120
    strategy:
      fail-fast: false
      matrix:
        python: ["3.11", "3.12", "3.13"]
    steps:
      - uses: actions/checkout@v5

      - uses: actions/setup-python@v6
        with:
          python-version: ${{ matrix.python }}
          cache: pip
          cache-dependency-path: environment.txt

      # .ci/run installs Debian's chromium with apt-get when there is no `chromium` command.
      # Ubuntu has no such package (its chromium is a snap), but the runner image ships
      # Google Chrome, which playwright drives the same way: name it `chromium`.
      - name: Chromium for the browser tests
        run: |
          if ! command -v chromium >/dev/null 2>&1; then
            sudo ln -sf "$(command -v google-chrome)" /usr/local/bin/chromium
          fi
          chromium --version

      - name: Test, build the book and the PDF (.ci/run)
        run: bash .ci/run

      - name: Keep the PDFs and the accessibility results
        if: always()
        uses: actions/upload-artifact@v6
        with:
          name: book-python${{ matrix.python }}
          path: |
            build/pdf/
            build/accessibility/
          if-no-files-found: ignore

      - name: Put the PDFs beside the HTML book (make pdf did; said again for the upload)
        if: matrix.python == '3.12' && github.event_name == 'push' && github.ref == 'refs/heads/main'
        run: mkdir -p build/_build/html/pdf && cp build/pdf/flightlib-*.pdf build/_build/html/pdf/

      - name: Upload the HTML book for Pages
        if: matrix.python == '3.12' && github.event_name == 'push' && github.ref == 'refs/heads/main'
        uses: actions/upload-pages-artifact@v4
        with:
          path: build/_build/html

  pages:
    name: publish the book
    if: github.event_name == 'push' && github.ref == 'refs/heads/main'
    needs: test
    runs-on: ubuntu-24.04
    permissions:
      pages: write
      id-token: write
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - name: Deploy to GitHub Pages
        id: deployment
        uses: actions/deploy-pages@v5
