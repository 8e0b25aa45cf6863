"""The classroom benchmark's student client reads the kernel websocket as the server writes it.

`benchmarks/classroom.py` drives each student's kernel over the Jupyter server's websocket. A
message that carries binary buffers (an explorer's ``ipywidgets.Image`` frame, sent when the
chapter displays its widget) arrives as a binary frame, not as JSON text; the client must tell
the two apart and hand binary frames to jupyter_server's decoder, checked here with frames made
by the server's own encoder.
"""

import importlib.util
import json
import sys
from pathlib import Path

import pytest
from jupyter_server.services.kernels.connection.base import serialize_binary_message

ROOT = Path(__file__).resolve().parent.parent


def _classroom():
    spec = importlib.util.spec_from_file_location("classroom_bench",
                                                  ROOT / "benchmarks" / "classroom.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module       # dataclasses look their module up while it loads
    spec.loader.exec_module(module)
    return module


MESSAGE = {"header": {"msg_type": "comm_msg", "msg_id": "1"}, "parent_header": {"msg_id": "0"},
           "metadata": {}, "content": {"data": {"method": "update"}}, "channel": "iopub"}


@pytest.mark.parametrize("buffers", [[b"\x89PNG\r\n" + bytes(range(256))],
                                     [b"first", b"", b"third part"]])
def test_binary_frame_gives_the_message_and_its_buffers(buffers):
    decode = _classroom().websocket_message
    got = decode(serialize_binary_message({**MESSAGE, "buffers": buffers}))
    assert {k: got[k] for k in MESSAGE} == MESSAGE
    assert got["buffers"] == buffers


def test_text_frame_is_json():
    decode = _classroom().websocket_message
    assert decode(json.dumps(MESSAGE)) == MESSAGE
