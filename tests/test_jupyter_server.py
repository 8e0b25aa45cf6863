"""`make lab` works: the real Jupyter server serves each MyST chapter as a notebook (jupytext)."""

import json
import sys
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from book import tooling
from tests.helpers import CHAPTERS

pytestmark = pytest.mark.server


@pytest.fixture(scope="module")
def server():
    try:
        with tooling.local_jupyter("jupyter_server") as (base, token, _runtime):
            yield base, token
    except RuntimeError as exc:
        pytest.fail(str(exc))


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_chapter_opens_as_notebook(server, chapter):
    base, token = server
    url = f"{base}/api/contents/chapters/{chapter.name}?type=notebook&content=1&token={token}"
    with urllib.request.urlopen(url, timeout=30) as response:
        model = json.loads(response.read())
    assert model["type"] == "notebook", f"{chapter.name} came back as {model['type']}"
    cells = model["content"]["cells"]
    assert sum(cell["cell_type"] == "code" for cell in cells) >= 3
    assert model["content"]["metadata"]["kernelspec"]["name"] == "python3"


def test_widgets_extension_is_installed():
    # ipywidgets 8 ships its JupyterLab extension as a prebuilt labextension.
    from jupyterlab_widgets import _jupyter_labextension_paths  # noqa: F401

    share = Path(sys.prefix) / "share" / "jupyter" / "labextensions" / "@jupyter-widgets"
    assert (share / "jupyterlab-manager").is_dir()
