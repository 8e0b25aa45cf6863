"""The one Chromium every browser step uses: the browser tests, the PDF, the drag benchmark.

:func:`chromium` finds the executable under the names Debian (``chromium``), Ubuntu
(``chromium-browser``) and Google (``google-chrome``, ``google-chrome-stable``, as on GitHub's
runners) give it; :func:`launch` starts it headless through playwright with the flags a
machine without a network needs. Standard library only, so ``make test``'s preflight can ask
before the venv exists.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

#: Executable names tried in order on ``PATH``, then the same names in /usr/bin.
NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
#: Flags for a headless run as root on a machine with no network: no sandbox (root), no GPU,
#: and none of the background services whose connections a closed network refuses.
FLAGS = ("--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--no-first-run", "--disable-sync")


def chromium() -> str | None:
    """The Chromium executable (``$FLIGHTLIB_CHROMIUM`` if set), or None when none is installed."""
    chosen = os.environ.get("FLIGHTLIB_CHROMIUM")
    if chosen:
        return chosen if Path(chosen).exists() else None
    for name in NAMES:
        found = shutil.which(name)
        if found:
            return found
    for name in NAMES:
        if Path("/usr/bin", name).exists():
            return str(Path("/usr/bin", name))
    return None


def launch(playwright):
    """A headless browser of ``playwright`` (a ``sync_playwright()`` handle) on :func:`chromium`.

    Raises ``RuntimeError`` saying how to install Chromium when it is missing.
    """
    path = chromium()
    if path is None:
        raise RuntimeError("Chromium is not installed: `sudo apt-get install chromium` on Debian "
                           "or Ubuntu (where it may be called chromium-browser); or set "
                           "FLIGHTLIB_CHROMIUM to a Chromium or Chrome executable")
    return playwright.chromium.launch(executable_path=path, args=list(FLAGS))
