r"""The real training loop end to end: compile time, then env steps/s and updates/s per chunk;
with --evals N, also the in-training evaluation (train.eval_episodes episodes), compiled, then
timed N times.

  python benchmarks/train_e2e.py --config configs/paper_ellipse_cmsac.yaml --chunks 3 --evals 3 \
      --out runs/bench/train_e2e.json
"""

from __future__ import annotations

import time

import jax

import cli
from common import report, timed, trainer_for


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--chunks", type=cli.positive, default=3, help="timed chunks after the compiling one")
    ap.add_argument("--evals", type=cli.nonnegative, default=0, help="timed evaluations after a compiling one")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    from cmsac_jax.run_dir import num_chunks, steps_per_chunk

    cfg, env, trainer, hp = trainer_for(args.config, args.set)
    t = time.perf_counter()
    state = jax.block_until_ready(trainer.init(jax.random.PRNGKey(0), hp))
    init_s = time.perf_counter() - t
    t = time.perf_counter()
    compiled = trainer.run_chunk.lower(state).compile()
    compile_s = time.perf_counter() - t
    rows = []
    for i in range(args.chunks):
        t = time.perf_counter()
        state, m = compiled(state)
        jax.block_until_ready(m)
        dt = time.perf_counter() - t
        steps = steps_per_chunk(cfg)
        updates = cfg.train.chunk_iterations * cfg.train.updates_per_step
        rows.append({"chunk": i, "seconds": dt, "env_steps_per_s": steps / dt, "updates_per_s": updates / dt})
    best = min(r["seconds"] for r in rows)
    total = num_chunks(cfg) * best + compile_s
    extra = {"compile_s": compile_s, "init_s": init_s, "projected_run_s": total,
             "total_env_steps": num_chunks(cfg) * steps_per_chunk(cfg)}
    if args.evals:
        first, best_eval, _ = timed(trainer.evaluate, state, jax.random.PRNGKey(1), repeats=args.evals)
        extra.update({"eval_first_s": first, "eval_s": best_eval, "eval_episodes": cfg.train.eval_episodes})
        print(f"evaluation of {cfg.train.eval_episodes} episodes: {best_eval:.3f} s (first call, compiling: {first:.1f} s)")
    report(f"training loop, {cfg.algo.name}, {cfg.train.num_envs} envs, G={cfg.train.updates_per_step}, "
           f"batch {cfg.algo.batch_size}", rows, args.out, extra)
    print(f"compile {compile_s:.1f} s, init {init_s:.1f} s; projected full run "
          f"({num_chunks(cfg) * steps_per_chunk(cfg):,} env steps, no eval): {total:.0f} s")


if __name__ == "__main__":
    cli.run(main)
