r"""Wall time of 1, 4 and 16 runs of one config trained in one vmapped program.

Each row times the same number of chunks (after a compiling call) for R runs with different
seeds; the target on a GPU is that 16 runs take at most 4x as long as 1.

  python benchmarks/sweep_scaling.py --config configs/paper_ellipse_cmsac.yaml --runs 1,4,16 \
      --chunks 2 --out runs/bench/sweep_scaling.json
"""

from __future__ import annotations

import time

import jax

import cli
from common import report, trainer_for


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--runs", type=cli.counts, default="1,4,16", help="comma-separated run counts, one row each")
    ap.add_argument("--chunks", type=cli.positive, default=2, help="timed chunks after the compiling one")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    from cmsac_jax.sweep import memory_terms

    cfg, env, trainer, hp = trainer_for(args.config, args.set)
    init = jax.jit(jax.vmap(trainer.init, in_axes=(0, None)))
    chunk = jax.jit(jax.vmap(trainer.chunk), donate_argnums=0)
    rows = []
    for r in args.runs:
        state = init(jax.random.split(jax.random.PRNGKey(0), r), hp)
        t = time.perf_counter()
        state, m = chunk(state)
        jax.block_until_ready(m)
        compile_s = time.perf_counter() - t
        t = time.perf_counter()
        for _ in range(args.chunks):
            state, m = chunk(state)
        jax.block_until_ready(m)
        dt = (time.perf_counter() - t) / args.chunks
        rows.append({"runs": r, "chunk_s": dt, "first_call_s": compile_s,
                     "state_gib": sum(memory_terms(state).values()) / 2**30,
                     "env_steps_per_s": r * cfg.train.num_envs * cfg.train.chunk_iterations / dt})
        del state
    first = rows[0]  # the ratio's name says which row it is against (1 run at the defaults)
    for row in rows:
        row[f"time_vs_{first['runs']}_run" + ("s" if first["runs"] > 1 else "")] = row["chunk_s"] / first["chunk_s"]
    report(f"sweep scaling: {cfg.algo.name}, {cfg.train.num_envs} envs/run, G={cfg.train.updates_per_step}",
           rows, args.out)


if __name__ == "__main__":
    cli.run(main)
