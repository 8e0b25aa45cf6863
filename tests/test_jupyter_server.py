"""`make lab` works: the real Jupyter server serves each MyST chapter as a notebook (jupytext)."""

import json
import os
import secrets
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from tests.conftest import CHAPTERS, ROOT

pytestmark = pytest.mark.server


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    port, token = _free_port(), secrets.token_hex(16)
    runtime = tmp_path_factory.mktemp("jupyter-runtime")
    env = {**os.environ, "JUPYTER_RUNTIME_DIR": str(runtime)}
    log_path = runtime / "server.log"
    log = open(log_path, "wb")  # noqa: SIM115 - closed at teardown
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyter_server", "--no-browser", "--ip=127.0.0.1",
         f"--port={port}", f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={ROOT}",
         "--ServerApp.port_retries=0", "--allow-root"],
        stdout=log, stderr=subprocess.STDOUT, env=env)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while True:
        try:
            urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2)
            break
        except (urllib.error.URLError, ConnectionError):
            if proc.poll() is not None or time.monotonic() > deadline:
                proc.kill()
                proc.wait()
                log.close()
                out = log_path.read_text(errors="replace")
                pytest.fail(f"jupyter server did not start:\n{out[-3000:]}")
            time.sleep(0.3)
    yield base, token
    proc.terminate()
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    log.close()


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
