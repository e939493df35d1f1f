"""Orbax checkpoints of the full training state, with the actor saved as its own item.

Layout of `<run>/checkpoints/<env_steps>/`:
  state/  the whole TrainState (params, targets, optimizer states, temperatures, RNG, env states,
          counters, replay buffer): enough to resume bit for bit.
  actor/  the actor parameters alone, so evaluation never reads the replay buffer.
  meta/   JSON: env steps, chunk index, and the shape signatures of `state` and of the actor (path,
          shape, dtype per leaf), used to refuse a resume or an evaluation whose config changes
          shapes before anything is restored.

Saves are asynchronous: `save` returns once the arrays are copied to host memory (so the caller
may donate or overwrite the device buffers at once; on a CPU the host copy may be a view, and
donation then gets a fresh buffer), and the files are written in the background while training
goes on. The next `save`, `wait` and `close` wait for the one in flight.

Orbax writes each step into a temporary folder and renames it when complete, so a process killed
mid-save leaves no step that looks finished. A finished step whose files were damaged afterwards
fails to restore; `restore_latest` then falls back to the previous good step and says so.
"""

from __future__ import annotations

import logging
import math
import os
import shutil
import sys
import time
from typing import Any, Sequence

import jax
import numpy as np
import orbax.checkpoint as ocp

from cmsac_jax.run_dir import CheckpointError


class _OrbaxNoise(logging.Filter):
    """Drops two orbax log records that say nothing to act on: the warning for every read-only
    manager (what evaluation asks for), and the traceback of a save's wait that Ctrl-C cut short
    (train.py then says how to resume)."""

    def filter(self, record: logging.LogRecord) -> bool:
        if record.exc_info and isinstance(record.exc_info[1], KeyboardInterrupt):
            return False
        return not record.getMessage().startswith("Given directory is read only")


logging.getLogger("absl").addFilter(_OrbaxNoise())


def _aborted_read_noise(previous):
    """A `sys.unraisablehook` that drops what a failed restore leaves behind and passes the rest on.

    When one array of a damaged step fails to read, orbax's event loop ends with that error while
    tensorstore's other reads are still in flight; each of them, finishing later on its own
    thread, tries to wake the closed loop and prints `RuntimeError: Event loop is closed` (over a
    hundred tracebacks for one smoke checkpoint, written across the lines train.py prints about
    the damage). The error itself has already been raised and reported."""

    def hook(unraisable) -> None:
        late_wake = (unraisable.exc_type is RuntimeError and str(unraisable.exc_value) == "Event loop is closed"
                     and any(c.co_name == "call_soon_threadsafe" for c in _codes(unraisable.exc_traceback)))
        if not late_wake:
            previous(unraisable)

    hook.quiets_aborted_reads = True
    return hook


def _codes(tb):
    """The code objects of a traceback's frames, outermost first."""
    while tb is not None:
        yield tb.tb_frame.f_code
        tb = tb.tb_next


class _AbandonedOrbaxRead(logging.Filter):
    """Drops asyncio's "exception was never retrieved" for a read of a damaged step (an orbax
    coroutine's or a tensorstore future's) that failed after another read of the step had already
    ended the restore with its own error."""

    def filter(self, record: logging.LogRecord) -> bool:
        if "exception was never retrieved" not in record.getMessage() or not record.exc_info:
            return True
        _, error, tb = record.exc_info
        return not ("tensorstore_spec" in str(error) or any(f"{os.sep}orbax{os.sep}" in c.co_filename for c in _codes(tb)))


if not getattr(sys.unraisablehook, "quiets_aborted_reads", False):
    sys.unraisablehook = _aborted_read_noise(sys.unraisablehook)
logging.getLogger("asyncio").addFilter(_AbandonedOrbaxRead())


def _flat(tree: Any) -> dict:
    """The non-empty leaves as {"00000": leaf, ...} in flatten order.

    Orbax refuses zero-size arrays (MJX data has some, e.g. `act` of a model without
    actuators), and they carry no values: they are rebuilt from the target's structure.
    """
    return {f"{i:05d}": x for i, x in enumerate(jax.tree.leaves(tree)) if math.prod(x.shape) > 0}


def _unflat(flat: dict, abstract: Any) -> Any:
    leaves, treedef = jax.tree.flatten(abstract)
    out = [flat[f"{i:05d}"] if f"{i:05d}" in flat else np.zeros(x.shape, x.dtype) for i, x in enumerate(leaves)]
    return jax.tree.unflatten(treedef, out)


def _abstract(tree: Any) -> Any:
    """ShapeDtypeStructs of the leaves, keeping their shardings (orbax restores into them)."""
    return jax.tree.map(lambda x: jax.ShapeDtypeStruct(np.shape(x), x.dtype, sharding=getattr(x, "sharding", None)), tree)


def shape_signature(tree: Any) -> list[list]:
    """[[path, shape, dtype], ...] for every leaf of a pytree (arrays or ShapeDtypeStructs)."""
    leaves = jax.tree_util.tree_flatten_with_path(tree)[0]
    return [[jax.tree_util.keystr(p), list(np.shape(x)), str(np.dtype(x.dtype))] for p, x in leaves]


def signature_mismatch(saved: list, expected: list) -> str | None:
    """A readable description of the first differences between two shape signatures, or None."""
    saved_d = {p: (tuple(s), d) for p, s, d in saved}
    exp_d = {p: (tuple(s), d) for p, s, d in expected}
    lines = []
    for p in exp_d:
        if p not in saved_d:
            lines.append(f"  {p}: not in the checkpoint")
        elif saved_d[p] != exp_d[p]:
            (s0, d0), (s1, d1) = saved_d[p], exp_d[p]
            lines.append(f"  {p}: checkpoint has {d0}{list(s0)}, this config needs {d1}{list(s1)}")
    for p in saved_d:
        if p not in exp_d:
            lines.append(f"  {p}: in the checkpoint but not in this config's state")
    if not lines:
        return None
    more = f"\n  ... and {len(lines) - 8} more" if len(lines) > 8 else ""
    return "\n".join(lines[:8]) + more


def move_aside(directory: str, steps: Sequence[int], why: str) -> str:
    """Moves these step folders of `directory` to `<directory>.<why>/` (kept, never deleted; each
    named `<step>-<unix time>`, so that a step moved aside twice keeps both); returns that folder."""
    aside = directory.rstrip("/") + "." + why
    os.makedirs(aside, exist_ok=True)
    for step in steps:
        shutil.move(os.path.join(directory, str(step)), os.path.join(aside, f"{step}-{int(time.time())}"))
    return aside


class Checkpointer:
    """Saves and restores TrainStates under `directory` (one orbax step per env-step count)."""

    def __init__(self, directory: str, max_to_keep: int | None = 3, read_only: bool = False):
        self.directory = os.path.abspath(directory)
        options = ocp.CheckpointManagerOptions(
            # read-only: none of the saving options, which orbax would otherwise reset with a warning each
            max_to_keep=None if read_only else max_to_keep,
            save_interval_steps=0 if read_only else 1,
            enable_async_checkpointing=not read_only,
            cleanup_tmp_directories=not read_only,  # what a process killed mid-save left behind
            create=not read_only,
            read_only=read_only,
        )
        self._read_only = read_only
        self._manager = self._reading(lambda: ocp.CheckpointManager(self.directory, options=options))

    def steps(self) -> list[int]:
        """The steps kept. A writing manager's own list is kept by its saves and deletions (read
        from disk when it opened): reading the folder again while a save is in flight would find
        the steps its background thread is still deleting, put them back on that list and delete
        them twice, or fail on a half-deleted one. A read-only one reads the folder afresh (again
        if a step vanished while it read: the run may be training, its old steps being deleted)."""
        if self._read_only:
            self._reading(self._manager.reload)
        return sorted(self._manager.all_steps())

    def _reading(self, read: Any) -> Any:
        """read(), which lists the folder; for a reader, again if a step vanished meanwhile (orbax
        raises either error): the run may be training, deleting its oldest steps."""
        tries = 20  # 3 ran out at times on one loaded core, a save every few ms
        for attempt in range(tries):
            try:
                return read()
            except (FileNotFoundError, NotADirectoryError):
                if not self._read_only or attempt == tries - 1:
                    raise
                time.sleep(0.1)

    def save(self, step: int, state: Any | None, actor_params: Any, meta: dict) -> None:
        """Starts saving `state` (None: the actor alone, as a sweep's per-run folders do) and the
        actor; returns once they are copied off the device (see `wait`)."""
        items = {"actor": ocp.args.StandardSave(_flat(actor_params))}
        meta = dict(meta, step=int(step), signature=None, actor_signature=shape_signature(actor_params))
        if state is not None:
            items["state"] = ocp.args.StandardSave(_flat(state))
            meta["signature"] = shape_signature(state)
        items["meta"] = ocp.args.JsonSave(meta)
        self._manager.save(int(step), args=ocp.args.Composite(**items), force=True)

    def delete(self, step: int) -> None:
        self._manager.delete(step)

    def wait(self) -> None:
        """Blocks until the save in flight (if any) is complete on disk."""
        self._manager.wait_until_finished()

    def meta(self, step: int) -> dict:
        return self._manager.restore(step, args=ocp.args.Composite(meta=ocp.args.JsonRestore()))["meta"]

    def restore_state(self, step: int, abstract_state: Any) -> tuple[Any, dict]:
        """Restores `state` at `step` into the structure of `abstract_state` (ShapeDtypeStructs).

        Leaves whose ShapeDtypeStruct carries a sharding are restored straight into it, whatever
        the devices that saved them (global arrays: resuming on another device count works)."""
        meta = self.meta(step)
        if meta.get("signature") is None:
            raise CheckpointError(f"checkpoint {self.directory}/{step} holds only the actor; it cannot resume training")
        mismatch = signature_mismatch(meta["signature"], shape_signature(abstract_state))
        if mismatch is not None:
            raise CheckpointError(
                f"checkpoint {self.directory}/{step} does not fit this config; its shapes differ:\n{mismatch}\n"
                "Resume with the run's own config.yaml (only keys that keep shapes, such as "
                "train.total_env_steps, may change), or start a new run with --out."
            )
        target = _flat(_abstract(abstract_state))
        restored = self._manager.restore(step, args=ocp.args.Composite(state=ocp.args.StandardRestore(target)))
        return _unflat(restored["state"], abstract_state), meta

    def restore_actor(self, step: int, abstract_actor: Any) -> tuple[Any, dict]:
        """The actor parameters alone, into the structure of `abstract_actor`."""
        meta = self.meta(step)
        mismatch = meta.get("actor_signature") and signature_mismatch(meta["actor_signature"],
                                                                       shape_signature(abstract_actor))
        if mismatch:  # refused before orbax starts reading (checkpoints before session 29 have no signature)
            raise CheckpointError(
                f"checkpoint {self.directory}/{step}: its actor does not fit this config; its shapes differ:\n{mismatch}")
        target = _flat(_abstract(abstract_actor))
        restored = self._manager.restore(step, args=ocp.args.Composite(actor=ocp.args.StandardRestore(target)))
        return _unflat(restored["actor"], abstract_actor), meta

    def restore_latest(self, abstract_state: Any) -> tuple[Any, dict] | None:
        """The newest step that restores cleanly; None if there are no steps.

        Damaged steps newer than it are moved aside to `<checkpoints>.damaged/` (kept for
        inspection, never deleted) so that the resumed run can write those steps again.
        """
        steps = self.steps()
        damaged = []
        for step in reversed(steps):
            try:
                restored = self.restore_state(step, abstract_state)
            except CheckpointError:
                raise
            except Exception as e:  # a damaged step: orbax raises many kinds of errors
                print(
                    f"warning: checkpoint step {step} in {self.directory} is damaged "
                    f"({type(e).__name__}: {str(e)[:200]}); trying the previous one",
                    file=sys.stderr,
                )
                damaged.append(step)
                continue
            if damaged:
                aside = move_aside(self.directory, damaged, "damaged")
                print(f"moved damaged step(s) {damaged} to {aside}", file=sys.stderr)
                self._manager.reload()
            return restored
        if steps:
            raise CheckpointError(f"no checkpoint in {self.directory} could be restored (tried steps {steps})")
        return None

    def close(self) -> None:
        # A writing manager starts removing what a killed save left behind as it opens, and orbax's
        # close does not wait for that: closed at once (a resume that has nothing to train), its
        # thread then failed at exit with "cannot schedule new futures after shutdown".
        await_cleanup = getattr(self._manager, "_maybe_await_cleanup_tmp_directory", None)
        if await_cleanup is not None:
            await_cleanup()
        self._manager.close()
