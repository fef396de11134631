"""The end of a job, from its worker process to the dispatcher: the "done" message and a large result beside it.

A stored result over SHARE_ABOVE_BYTES is written to a memory file (``memfd_create``, Linux) whose descriptor
follows the message over the same socket (SCM_RIGHTS): pushing 2 MB through the socket takes 3-6 ms of alternating
200 KB writes and reads, the memory file under a millisecond. Elsewhere, or if that fails, the result travels in
the message itself.
"""

import os
from multiprocessing import reduction

SHARE_ABOVE_BYTES = 64 * 2**10  # Stored results longer than this go to the dispatcher in a memory file.
SHARED = "memfd"  # Marker of such a result in the "done" message: (SHARED, length); the file's descriptor follows.


def send_done(conn, status: str, message: str, blob: bytes | None, timings: dict) -> None:
    """In the worker: ``("done", status, message, blob or (SHARED, length), timings)`` on ``conn``."""
    if blob is not None and len(blob) > SHARE_ABOVE_BYTES and hasattr(os, "memfd_create"):
        try:
            fd = os.memfd_create("cranksim-result", os.MFD_CLOEXEC)
        except OSError:
            fd = None
        if fd is not None:
            try:
                view = memoryview(blob)
                while view:
                    view = view[os.write(fd, view):]
            except OSError:  # e.g. no memory for it: the plain message below
                os.close(fd)
            else:
                try:
                    conn.send(("done", status, message, (SHARED, len(blob)), timings))
                    reduction.send_handle(conn, fd, os.getppid())  # if this fails, the dispatcher fails the job
                finally:
                    os.close(fd)
                return
    conn.send(("done", status, message, blob, timings))


def receive_shared(conn, length: int, timeout: float) -> bytes:
    """In the dispatcher, after a "done" message with ``(SHARED, length)``: the result from the memory file whose
    descriptor follows on ``conn``; OSError if it does not come within ``timeout`` s or is short."""
    if not conn.poll(timeout):
        raise OSError(f"the result's memory file did not arrive within {timeout:g} s")
    fd = reduction.recv_handle(conn)
    try:
        chunks, offset = [], 0
        while offset < length:
            chunk = os.pread(fd, length - offset, offset)
            if not chunk:
                raise OSError(f"the result's memory file holds {offset} of {length} bytes")
            chunks.append(chunk)
            offset += len(chunk)
    finally:
        os.close(fd)
    return b"".join(chunks)
