"""Ctrl-C and SIGTERM for train.py and evaluate.py. No jax here: both scripts install the
SIGTERM handler before anything heavy is imported.

`timeout`, `kill` and a scheduler's preemption send SIGTERM, whose Python default ends the
process at once: a run's save in flight is cut, and no resume line is printed; an evaluation
leaves an empty folder that refuses the same command. `stop_on_sigterm` makes SIGTERM raise
KeyboardInterrupt, so it takes Ctrl-C's path in both scripts."""

from __future__ import annotations

import contextlib
import signal
import threading


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def stop_on_sigterm() -> None:
    """From now on, SIGTERM raises KeyboardInterrupt as Ctrl-C does (main thread only)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _raise_interrupt)


def _interrupting() -> list[signal.Signals]:
    """The signals that raise KeyboardInterrupt now: SIGINT with Python's own handler (a process
    started in the background inherits it ignored, and Python leaves it so), SIGTERM once
    stop_on_sigterm has run."""
    return [s for s, handler in ((signal.SIGINT, signal.default_int_handler), (signal.SIGTERM, _raise_interrupt))
            if signal.getsignal(s) is handler]


@contextlib.contextmanager
def held_interrupt():
    """Holds a Ctrl-C or SIGTERM that comes inside the block until the block ends, then raises
    KeyboardInterrupt: a checkpoint save cut short while it is being started leaves orbax's
    background threads to fail at exit, where one that has started is finished or dropped by
    close(). Only in the main thread (elsewhere the block runs as it is)."""
    held = _interrupting() if threading.current_thread() is threading.main_thread() else []
    caught = []
    previous = {s: signal.signal(s, lambda *_: caught.append(True)) for s in held}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    if caught:
        raise KeyboardInterrupt
