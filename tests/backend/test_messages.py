"""The "done" message of a worker: a large result beside it in a memory file, a small one inside it."""

import multiprocessing as mp
import os

import pytest

from backend.jobs.messages import SHARE_ABOVE_BYTES, SHARED, receive_shared, send_done


def _child(conn, blob):
    send_done(conn, "succeeded", "", blob, {"run_s": 0.1})
    conn.close()


@pytest.mark.parametrize("size", [10, SHARE_ABOVE_BYTES + 1, 3 * 2**20])
def test_a_result_arrives_whole_from_another_process(size):
    blob = b"{" + os.urandom(size // 2).hex().encode()[: size - 2] + b"}"
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=True)
    process = ctx.Process(target=_child, args=(child, blob))
    process.start()
    child.close()
    _, status, _, sent, timings = parent.recv()
    if size > SHARE_ABOVE_BYTES and hasattr(os, "memfd_create"):
        assert sent == (SHARED, len(blob))  # the message carries only the length
        sent = receive_shared(parent, sent[1], timeout=10)
    process.join(10)
    assert status == "succeeded" and timings == {"run_s": 0.1} and sent == blob


def test_a_memory_file_that_does_not_come_is_an_error_not_a_hang():
    parent, child = mp.Pipe(duplex=True)
    with pytest.raises(OSError, match="did not arrive within 0.1 s"):
        receive_shared(parent, 100, timeout=0.1)
    child.close()  # the worker is gone: end of file
    with pytest.raises((EOFError, OSError)):
        receive_shared(parent, 100, timeout=1)
