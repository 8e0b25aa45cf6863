"""Sphinx extension: accessibility fixes of the built pages and the print style sheet.

* The bibliography: docutils 0.21 writes a citation list as ``<div role="list">`` whose
  entries carry ``role="doc-biblioentry"``, a role DPUB-ARIA 1.1 deprecated and which is not
  the ``listitem`` a list must contain (axe-core: aria-required-children, critical). The
  entries are given ``role="listitem"``.
* ``static/flightlib-print.css``: the rules for paper, used by every page when printed and by
  ``make pdf`` (the single-page build printed by Chromium): no navigation, sidebars or
  buttons; each chapter on a new page; figures kept whole; the explorers' sweeps shown as their
  first frame without the player controls.
* ``static/flightlib-screen.js``: the header's menu buttons forward their clicks to the
  buttons the themes' handlers are attached to, so the contents drawer opens on a phone and
  the sidebar collapses on a desktop.
* ``static/flightlib-screen.css``: display and inline equations wider than the column, and
  wide tables, scroll inside their own box (tables with a shadow at the hidden edge).
"""

from __future__ import annotations

from pathlib import Path

STATIC = Path(__file__).parent / "static"


def _listitem_citations(app, pagename, templatename, context, doctree):
    body = context.get("body")
    if body and 'role="doc-biblioentry"' in body:
        context["body"] = body.replace('role="doc-biblioentry"', 'role="listitem"')


def _add_static(app):
    if str(STATIC) not in app.config.html_static_path:
        app.config.html_static_path.append(str(STATIC))


def setup(app):
    # myst-nb registers its hide-input wrapper for the "html" translator only; the single-page
    # build that `make pdf` prints has its own handler table, so the same visitors go there too.
    from myst_nb.sphinx_ import HideCodeCellNode, depart_HideCellInput, visit_HideCellInput

    app.add_node(HideCodeCellNode, override=True,
                 singlehtml=(visit_HideCellInput, depart_HideCellInput))
    app.connect("builder-inited", _add_static)
    app.connect("html-page-context", _listitem_citations)
    app.add_css_file("flightlib-print.css")
    app.add_css_file("flightlib-screen.css")
    app.add_js_file("flightlib-screen.js")
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
