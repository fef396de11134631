"""Worker processes end with the server process, however it ends (SIGKILL included).

Three layers, each enough on Linux, the last two everywhere:

1. Parent-death signals (``prctl(PR_SET_PDEATHSIG, SIGKILL)``): the forkserver, started by the
   dispatcher thread, dies with it (and so with the server); each worker, forked by the forkserver,
   dies with the forkserver. The setting is per process and cleared by fork, so both set it.
2. A watchdog thread in each running worker: end of file on its pipe to the dispatcher, or the
   server's pid gone, ends the process at once (``os._exit``).
3. At start-up the runner kills what is left of an earlier server's workers (:func:`kill_leftovers`),
   so a restarted server never runs a job twice at the same time.
"""

import ctypes
import os
import signal
import threading
import time

PR_SET_PDEATHSIG = 1  # prctl option: the signal this process gets when the thread that forked it ends.
SERVER_PID_ENV = "CRANKSIM_SERVER_PID"  # Pid of the server, set before the forkserver starts (inherited).
WATCH_S = 0.25  # Period of a worker's check that the server is still there.
ORPHAN_EXIT = 75  # Exit code of a worker or forkserver that found the server gone.
LEFTOVER_WAIT_S = 5.0  # Longest wait for a leftover worker to end after SIGKILL.
FORKSERVER_MARK = "multiprocessing.forkserver"  # In the command line of the forkserver and of its workers.


def die_with_parent(sig: int = signal.SIGKILL) -> bool:
    """Have Linux send ``sig`` to this process when its parent thread ends; False where prctl is missing."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def mark_server() -> None:
    """Record this process as the server, for the forkserver and workers it starts."""
    os.environ[SERVER_PID_ENV] = str(os.getpid())


def server_pid() -> int | None:
    try:
        return int(os.environ[SERVER_PID_ENV])
    except (KeyError, ValueError):
        return None


def alive(pid: int) -> bool:
    """True while process ``pid`` exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False
    except OSError:  # no /proc: ask the kernel
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True


def guard_forkserver() -> None:
    """In the forkserver (a direct child of the server): die with the server; exit if it is already gone."""
    pid = server_pid()
    if pid is None:
        return
    die_with_parent()
    if os.getppid() != pid:  # the server died before the signal was armed
        os._exit(ORPHAN_EXIT)


def guard_worker(conn) -> threading.Event:
    """In a worker with a task: die with the forkserver, and watch the server; set the returned event
    before closing ``conn`` (the end of the job), which stops the watchdog."""
    die_with_parent()
    done = threading.Event()
    pid = server_pid()

    def watch():
        while not done.is_set():
            try:
                if conn.poll(WATCH_S) and not done.is_set():
                    conn.recv()  # nothing is sent to a running worker; end of file raises
            except (EOFError, OSError):
                if not done.is_set():
                    os._exit(ORPHAN_EXIT)
                return
            if pid is not None and not alive(pid) and not done.is_set():
                os._exit(ORPHAN_EXIT)

    if pid is not None and not alive(pid):
        os._exit(ORPHAN_EXIT)
    threading.Thread(target=watch, name="cranksim-watchdog", daemon=True).start()
    return done


def orphaned_worker(pid: int) -> bool:
    """True if ``pid`` is a forkserver process of a cranksim server that is gone (its environment says which)."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            if FORKSERVER_MARK.encode() not in f.read():
                return False
        with open(f"/proc/{pid}/environ", "rb") as f:
            entries = f.read().split(b"\0")
    except OSError:
        return False
    prefix = f"{SERVER_PID_ENV}=".encode()
    owner = next((e[len(prefix):] for e in entries if e.startswith(prefix)), b"")
    return owner.isdigit() and int(owner) != os.getpid() and not alive(int(owner))


def kill_leftovers(pids) -> list[int]:
    """SIGKILL those of ``pids`` that are orphaned workers (:func:`orphaned_worker`); the pids killed.

    Waits up to LEFTOVER_WAIT_S for them to be gone."""
    killed = []
    for pid in {p for p in pids if p and p != os.getpid()}:
        if alive(pid) and orphaned_worker(pid):
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except OSError:
                pass
    deadline = time.monotonic() + LEFTOVER_WAIT_S
    while any(alive(p) for p in killed) and time.monotonic() < deadline:
        time.sleep(0.02)
    return killed
