"""How far apart are one learn step's results with XLA's dot merger on and off? (Session 49, on a GPU.)

Session 48's merger_equal.py compared two chunks of training, where rounding differences grow with every
update, and reported one absolute figure without its leaf or scale. This compares one `Trainer.learn` call
(train.updates_per_step updates) from one learner and one replay, compiled twice in one process with the
merger at XLA's default (32 MB) and off (0, the GPU default since session 49); per float leaf of the new
learner and the metrics it prints the largest absolute difference and that difference over the leaf's
largest magnitude, worst leaves first. Float rounding alone gives relative differences near 1e-6 to 1e-4.

  python docs/bench/gpu-2026-12-24-s49/calls/merger_rounding.py [--set KEY=VALUE ...] [--out F.json]
"""

import argparse
import json
import sys

import jax
import numpy as np

sys.path.insert(0, "benchmarks")
from common import full_replay, trainer_for  # noqa: E402


def leaf_gaps(a, b):
    """(path, max |a - b|, that over max |a|) for each float leaf of two like trees."""
    rows = []
    for (path, x), y in zip(jax.tree_util.tree_leaves_with_path(a), jax.tree.leaves(b)):
        if not np.issubdtype(np.asarray(x).dtype, np.floating) or not np.size(x):
            continue
        x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
        gap = float(np.nanmax(np.abs(x - y))) if np.isfinite(x).any() else 0.0
        scale = float(np.nanmax(np.abs(x)))
        rows.append((jax.tree_util.keystr(path), gap, gap / scale if scale else gap))
    return sorted(rows, key=lambda r: -r[2])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--top", type=int, default=8)
    p.add_argument("--out", default=None)
    a = p.parse_args()
    cfg, env, trainer, hp = trainer_for(a.config, a.set)
    state = jax.jit(trainer.init)(jax.random.PRNGKey(0), hp)
    replay = full_replay(state.replay)
    key = jax.random.PRNGKey(7)
    learn = jax.jit(trainer.learn)
    out = {}
    for name, mb in (("merger_32mb", 32), ("merger_off", 0)):
        program = learn.lower(state.learner, replay, key, hp).compile(
            compiler_options={"xla_gpu_dot_merger_threshold_mb": mb})
        out[name] = jax.device_get(program(state.learner, replay, key, hp))
    moved = leaf_gaps(state.learner, out["merger_off"][0])  # how far the learn step moved each leaf
    gaps = leaf_gaps(out["merger_32mb"], out["merger_off"])
    row = {"device": jax.devices()[0].device_kind, "updates": cfg.train.updates_per_step,
           "worst": [{"leaf": k, "max_abs_diff": g, "relative": r} for k, g, r in gaps[:a.top]],
           "largest_relative": gaps[0][2] if gaps else 0.0,
           "smallest_relative_move": min(r for _, _, r in moved) if moved else 0.0}
    print(json.dumps(row, indent=1))
    if a.out:
        with open(a.out, "x") as f:
            json.dump(row, f, indent=1)


if __name__ == "__main__":
    main()
