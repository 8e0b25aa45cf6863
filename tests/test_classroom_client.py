"""The classroom benchmark's student client reads the kernel websocket as the server writes it.

`benchmarks/classroom.py` drives each student's kernel over the Jupyter server's websocket. A
message that carries binary buffers (an explorer's ``ipywidgets.Image`` frame, sent when the
chapter displays its widget) arrives as a binary frame, not as JSON text; the client must tell
the two apart and hand binary frames to jupyter_server's decoder, checked here with frames made
by the server's own encoder.
"""

import json

import pytest
from jupyter_server.services.kernels.connection.base import serialize_binary_message

from tests.helpers import load_benchmark

MESSAGE = {"header": {"msg_type": "comm_msg", "msg_id": "1"}, "parent_header": {"msg_id": "0"},
           "metadata": {}, "content": {"data": {"method": "update"}}, "channel": "iopub"}


@pytest.mark.parametrize("buffers", [[b"\x89PNG\r\n" + bytes(range(256))],
                                     [b"first", b"", b"third part"]])
def test_binary_frame_gives_the_message_and_its_buffers(buffers):
    decode = load_benchmark("classroom").websocket_message
    got = decode(serialize_binary_message({**MESSAGE, "buffers": buffers}))
    assert {k: got[k] for k in MESSAGE} == MESSAGE
    assert got["buffers"] == buffers


def test_text_frame_is_json():
    decode = load_benchmark("classroom").websocket_message
    assert decode(json.dumps(MESSAGE)) == MESSAGE
