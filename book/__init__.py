"""The book around the chapters: configuration, front and back matter, and its build tooling.

``book.tooling`` converts, executes, lints and compares the chapters for the Makefile
(``python -m book.tooling CMD`` from the repository root); ``book/_ext`` is the Sphinx extension
that renders the reproduction ledger. The book is not part of the installed library.
"""
