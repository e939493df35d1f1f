"""Ctrl-C and SIGTERM for train.py and evaluate.py. No jax here: both scripts install the
SIGTERM handler before anything heavy is imported.

`timeout`, `kill` and a scheduler's preemption send SIGTERM, whose Python default ends the
process at once: a run's save in flight is cut, and no resume line is printed; an evaluation
leaves an empty folder that refuses the same command. With `stop_on_sigterm`, a SIGTERM only
notes the request, and the scripts stop at their next safe point (`raise_if_stopped`: between
chunks, before the run or the evaluation starts, between an evaluation's runs), taking Ctrl-C's
path from there. The handler raises nothing itself: an exception raised wherever the main thread
happens to be can be dropped (inside a garbage collector callback, which jax installs, Python
prints it and goes on) or can crash the process (inside a C extension's import)."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading

_requested: list[int] = []  # the stop signals received (stop_on_sigterm's handler)
_left_running: list[str] = []  # work that a stop left running in threads (`left_running`)


def _note(signum, frame):
    _requested.append(signum)


def stop_on_sigterm() -> None:
    """From now on a SIGTERM asks for a stop at the next `raise_if_stopped` (main thread only)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _note)


def raise_if_stopped() -> None:
    """Raises KeyboardInterrupt if a SIGTERM has come: it then stops the script as a Ctrl-C would."""
    if _requested:
        raise KeyboardInterrupt


def exit_status() -> int:
    """A stopped script's exit status, as a shell gives a process that a signal ended: 143 after
    a SIGTERM, 130 after a Ctrl-C."""
    return 128 + (signal.SIGTERM if _requested else signal.SIGINT)


def stop_signal() -> str:
    """What stopped the script, as its last line names it."""
    return "SIGTERM" if _requested else "Ctrl-C"


@contextlib.contextmanager
def held_interrupt():
    """Holds a Ctrl-C (SIGINT) that comes inside the block until the block ends, then raises it:
    a checkpoint save cut short while it is being started leaves orbax's background threads to
    fail at exit, where one that has started is finished or dropped by close(). Only in the main
    thread with Python's own SIGINT handler in place (elsewhere the block runs as it is); a SIGTERM
    raises nothing here anyway (stop_on_sigterm)."""
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda *_: caught.append(True))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt


def left_running(what: str) -> None:
    """Notes that a stop left `what` running in threads that nothing can cut short (XLA compiling:
    it holds no GIL and checks no flag), so that `exit` does not wait for them."""
    _left_running.append(what)


def wait_for(fn, what: str):
    """fn() in a thread of its own while the main thread waits a moment at a time, so that a
    Ctrl-C or SIGTERM stops the wait at once rather than when fn returns (XLA compiling or running
    a program holds no GIL and checks no flag). A stop leaves fn running (`left_running(what)`);
    fn's own exception is raised here. Outside the main thread fn() runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        return fn()
    box, done = {}, threading.Event()

    def work():
        try:
            box["value"] = fn()
        except BaseException as e:  # whatever fn raises is raised in the waiting thread
            box["error"] = e
        finally:
            done.set()

    # An Event, not Thread.join and is_alive: a Ctrl-C that interrupts join can mark the thread as
    # stopped while it runs on (CPython issue 90882, bpo-46726), so the stop would not be noted.
    try:
        threading.Thread(target=work, name=what, daemon=True).start()
        while not done.wait(0.2):
            raise_if_stopped()
    except KeyboardInterrupt:
        if not done.is_set():
            left_running(what)
        raise
    if "error" in box:
        raise box["error"]
    return box["value"]


def exit(status: int) -> None:
    """Ends the script with `status`. Where a stop left work running in threads (`left_running`),
    Python would wait for those threads at exit, as long as the work takes (a minute of compiling on
    a 2-core CPU), after the script had said it stopped: the streams are flushed and the process
    ends at once instead. The caller has closed its files and checkpointers by then."""
    if not _left_running:
        sys.exit(status)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
