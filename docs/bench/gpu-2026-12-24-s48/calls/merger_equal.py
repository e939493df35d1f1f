"""Does XLA's dot merger change what the training program computes? (Session 48, on a GPU.)

The sweep's chunk for R runs (vmapped, as sweep_scaling.py runs it) compiled twice in one process, with the
dot merger on (XLA's default) and off (this program alone: compiler option xla_gpu_dot_merger_threshold_mb=0),
each run from the same initial state for the same chunks; prints how far the two final states and metrics are
apart (max abs difference over every float leaf, and whether they are bit for bit the same).

  python docs/bench/gpu-2026-12-24-s48/calls/merger_equal.py --runs 16 --chunks 2 [--set KEY=VALUE ...]
"""

import argparse
import json
import sys

import jax
import jax.numpy as jnp
import numpy as np

sys.path.insert(0, "benchmarks")
from common import trainer_for  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--runs", type=int, default=16)
    p.add_argument("--chunks", type=int, default=2)
    p.add_argument("--out", default=None)
    a = p.parse_args()
    cfg, env, trainer, hp = trainer_for(a.config, a.set)
    init = jax.jit(jax.vmap(trainer.init, in_axes=(0, None)))
    chunk = jax.jit(jax.vmap(trainer.chunk))
    state0 = init(jax.random.split(jax.random.PRNGKey(0), a.runs), hp)
    results = {}
    for name, options in (("merger", None), ("nomerger", {"xla_gpu_dot_merger_threshold_mb": 0})):
        program = chunk.lower(state0).compile(compiler_options=options)
        state, metrics = state0, None
        for _ in range(a.chunks):
            state, metrics = program(state)
        results[name] = jax.device_get((state, metrics))
    diffs, same = [], True
    for x, y in zip(jax.tree.leaves(results["merger"]), jax.tree.leaves(results["nomerger"])):
        x, y = np.asarray(x), np.asarray(y)
        same &= bool(np.array_equal(x, y, equal_nan=bool(jnp.issubdtype(x.dtype, jnp.floating))))
        if jnp.issubdtype(x.dtype, jnp.floating) and x.size:
            diffs.append(float(np.max(np.abs(x.astype(np.float64) - y.astype(np.float64)))))
    row = {"runs": a.runs, "chunks": a.chunks, "bit_for_bit": same, "max_abs_diff": max(diffs) if diffs else 0.0,
           "device": jax.devices()[0].device_kind}
    print(json.dumps(row))
    if a.out:
        with open(a.out, "x") as f:
            json.dump(row, f)


if __name__ == "__main__":
    main()
