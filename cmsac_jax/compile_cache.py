"""JAX's persistent compilation cache, on by default for `train.py` and `evaluate.py`.

A compiled program is stored on disk under a key made of its HLO, the compile options, the
device kind and the jax/XLA versions, so a later process that builds the same program (the
same config up to traced values: another seed, another learning rate, a resumed run, the
evaluation of any checkpoint of it) loads it instead of compiling it again. Only compilations
longer than JAX's `jax_persistent_cache_min_compile_time_secs` (1 s) are stored.

Where it lives:
  JAX_COMPILATION_CACHE_DIR   set: JAX's own setting, used as it is
  CMSAC_COMPILE_CACHE         a folder, or `off` to compile everything afresh (empty: the default)
  default                     $XDG_CACHE_HOME/cmsac-jax/jax (~/.cache/cmsac-jax/jax)
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading

ENV_VAR = "CMSAC_COMPILE_CACHE"
OFF = ("off", "0", "false", "no", "none")


def default_dir() -> str:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "cmsac-jax", "jax")


def enable() -> str | None:
    """Points JAX's persistent compilation cache at its folder; returns the folder (None: off).

    Call before anything is compiled: JAX decides at its first compilation whether the process
    uses a cache. A folder that cannot be created is reported on stderr and the process compiles
    without a cache; it is never an error. The cache is not pruned: delete the folder to reclaim
    its space."""
    import jax

    if os.environ.get("JAX_COMPILATION_CACHE_DIR"):
        return os.environ["JAX_COMPILATION_CACHE_DIR"]  # JAX read it when it was imported
    folder = os.environ.get(ENV_VAR, "").strip() or default_dir()
    if folder.lower() in OFF:
        return None
    folder = os.path.abspath(os.path.expanduser(folder))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        print(f"warning: compilation cache disabled: cannot create {folder} ({e}); set {ENV_VAR} to a writable "
              f"folder, or to 'off'", file=sys.stderr)
        return None
    jax.config.update("jax_compilation_cache_dir", folder)
    return folder


class CacheCount:
    """How many compilations the persistent cache answered."""

    def __init__(self):
        self.hits = 0
        self._lock = threading.Lock()

    def _on_event(self, event: str, **_) -> None:
        if event == _HIT:
            with self._lock:
                self.hits += 1

    def message(self, what: str, seconds: float, programs: int) -> str:
        """The line that reports compiling `programs` programs: 'loaded WHAT from the compilation
        cache' when the cache answered every one, else 'compiled WHAT', with how many it answered."""
        if self.hits >= programs > 0:
            return f"loaded {what} from the compilation cache in {seconds:.1f} s"
        note = f" ({self.hits} of {programs} from the compilation cache)" if self.hits else ""
        return f"compiled {what} in {seconds:.1f} s{note}"


_HIT = "/jax/compilation_cache/cache_hits"


@contextlib.contextmanager
def counting():
    """Counts the persistent cache's answers to the compilations made inside the block (from any
    thread), through JAX's monitoring events."""
    import jax.monitoring

    count = CacheCount()
    jax.monitoring.register_event_listener(count._on_event)
    try:
        yield count
    finally:
        jax.monitoring.unregister_event_listener(count._on_event)
