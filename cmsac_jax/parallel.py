"""Training on several devices: one mesh, a sharding per TrainState leaf, and XLA does the rest.

The mesh has two axes, of the first `train.devices` devices:

    runs  the leading run axis of a vmapped sweep (sweep-parallel: independent learners)
    data  the env copies (num_envs axis of `env_state`, `episode_return`, `episode_length`) and
          the replay rows (capacity axis of `replay.data`)

Everything else (parameters, targets, optimizer states, temperatures, RNG key, counters,
hyperparameters) is replicated over `data`, and split over `runs` in a sweep. A single run has
a mesh of shape (1, devices).

The compiled program is the one a single device runs: `jax.jit` with these shardings on its
inputs and outputs, partitioned by XLA's SPMD partitioner, which inserts the collectives (the
batch gathered from the sharded replay rows, the means over the batch that make the gradient
one average over devices). So there is one logical learner per run, whatever the device count.
Random numbers come from JAX's partitionable threefry (`jax_threefry_partitionable`, on by
default), so the values drawn do not depend on the layout: results equal one device's up to
the order of float reductions.

Checkpoints hold global arrays; a restore places them in the current mesh's shardings, so a run
can resume on another device count as long as the shapes (and these divisibility rules) allow.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import jax
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec

from cmsac_jax.config import ConfigError, TrainConfig

RUNS, DATA = "runs", "data"


def mesh_shape(train: TrainConfig, num_visible: int, num_runs: int | None) -> tuple[int, int]:
    """(run devices, data devices) for `num_runs` sweep runs (None: a single run).

    Raises ConfigError naming the key when the devices cannot split the arrays evenly.
    """
    devices = num_visible if train.devices is None else train.devices
    if devices > num_visible:
        raise ConfigError(f"train.devices: {devices} asked for but only {num_visible} device(s) are visible")
    if num_runs is None:
        if train.run_devices not in (None, 1):
            raise ConfigError(f"train.run_devices: {train.run_devices} needs a sweep (a run axis); a single run uses 1")
        runs = 1
    else:
        runs = math.gcd(num_runs, devices) if train.run_devices is None else train.run_devices
        if devices % runs:
            raise ConfigError(f"train.run_devices: must divide the {devices} device(s) in use, got {runs}")
        if num_runs % runs:
            raise ConfigError(f"train.run_devices: the sweep's {num_runs} runs do not split evenly over {runs} devices")
    data = devices // runs
    where = f"the {data} data-parallel device(s) (train.devices={train.devices}, {runs} for runs)"
    if train.num_envs % data:
        raise ConfigError(f"train.num_envs: {train.num_envs} is not divisible by {where}; "
                          "change train.num_envs or train.devices")
    if train.buffer_capacity % data:
        raise ConfigError(f"train.buffer_capacity: {train.buffer_capacity} is not divisible by {where}; "
                          "change train.buffer_capacity or train.devices")
    return runs, data


def make_mesh(train: TrainConfig, num_runs: int | None = None, devices: Sequence[Any] | None = None) -> Mesh:
    """The ("runs", "data") mesh over the first devices that `train.devices` asks for."""
    devices = list(jax.devices() if devices is None else devices)
    runs, data = mesh_shape(train, len(devices), num_runs)
    return Mesh(np.array(devices[: runs * data]).reshape(runs, data), (RUNS, DATA))


def state_specs(state: Any, batched: bool) -> Any:
    """A PartitionSpec per TrainState leaf (of arrays or ShapeDtypeStructs)."""
    lead = (RUNS,) if batched else ()
    rest, rows = PartitionSpec(*lead), PartitionSpec(*lead, DATA)
    as_rows = lambda tree: jax.tree.map(lambda _: rows, tree)
    specs = jax.tree.map(lambda _: rest, state)
    return specs.replace(
        env_state=as_rows(state.env_state),
        episode_return=rows,
        episode_length=rows,
        replay=specs.replay.replace(data=as_rows(state.replay.data)),
    )


def state_shardings(mesh: Mesh, state: Any, batched: bool) -> Any:
    """A NamedSharding per TrainState leaf: the layout the state lives in between chunks."""
    return jax.tree.map(lambda s: NamedSharding(mesh, s), state_specs(state, batched))


def per_run(mesh: Mesh, batched: bool) -> NamedSharding:
    """Arrays with one entry per run (metrics, eval keys): split over runs, else replicated."""
    return NamedSharding(mesh, PartitionSpec(RUNS) if batched else PartitionSpec())


def with_shardings(abstract: Any, shardings: Any) -> Any:
    """ShapeDtypeStructs that carry the shardings, for restoring a checkpoint straight into them."""
    return jax.tree.map(lambda x, s: jax.ShapeDtypeStruct(x.shape, x.dtype, sharding=s), abstract, shardings)


def repeat_runs(tree: Any, num_runs: int) -> Any:
    """`tree` stacked `num_runs` times along a new leading run axis (the same values per run)."""
    return jax.tree.map(lambda x: np.stack([np.asarray(x)] * num_runs), tree)


def compile_loop(mesh: Mesh, trainer: Any, batched: bool, init_args: tuple, eval_apart: bool = True) -> tuple:
    """The trainer's `init`, `run_chunk` (state donated) and its evaluation, vmapped over a leading
    run axis for a sweep (`batched`), jitted for the mesh's layout.

    init_args: what `init` takes (a key and Hyperparams; stacked along the run axis in a sweep).
    eval_apart: the evaluation's parts (`trainer.eval_parts`) as programs of their own; False: the
    whole evaluation (`trainer.evaluate`) as one program.
    Returns (abstract state, state shardings, init, run_chunk, evaluate), evaluate a tuple of
    programs, each (state, key) -> its share of the evaluation's numbers.
    """
    wrap = jax.vmap if batched else (lambda f: f)
    init, chunk = wrap(trainer.init), wrap(trainer.chunk)
    abstract = jax.eval_shape(init, *init_args)
    shardings = state_shardings(mesh, abstract, batched)
    run = per_run(mesh, batched)
    evaluate = tuple(jax.jit(wrap(part), in_shardings=(shardings, run), out_shardings=run)
                     for part in (trainer.eval_parts if eval_apart else (trainer.evaluate,)))
    return (
        abstract,
        shardings,
        jax.jit(init, out_shardings=shardings),
        jax.jit(chunk, in_shardings=(shardings,), out_shardings=(shardings, run), donate_argnums=0),
        evaluate,
    )
