r"""Gradient updates per second of the C-MSAC learner inside a compiled loop (no env stepping).

One update = both agents' actors, every phase's twin critics, temperatures and targets, with
phase selection and the J_k estimate, on a batch sampled from a full replay buffer. Agents and
phases are vmapped axes of one parameter pytree.

  python benchmarks/update_throughput.py --config configs/paper_ellipse_cmsac.yaml \
      --batch-sizes 256,512 --updates 200 --out runs/bench/update_throughput.json
"""

from __future__ import annotations

import jax

import cli
from common import full_replay, load_config, make_env, report, timed


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--batch-sizes", type=cli.counts, default="256,512", help="comma-separated algo.batch_size values, one row each")
    ap.add_argument("--updates", type=cli.positive, default=200, help="updates per timed call (one lax.scan)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    cli.refuse_own_keys(args.set, {"algo.batch_size": "--batch-sizes", "train.updates_per_step": "--updates",
                                   "train.buffer_capacity": None, "train.num_envs": None})
    from cmsac_jax.training import Hyperparams, make_trainer

    rows = []
    for batch in args.batch_sizes:
        cfg = load_config(args.config, args.set + [f"algo.batch_size={batch}", f"train.updates_per_step={args.updates}",
                                                   "train.buffer_capacity=100000", "train.num_envs=64"])
        env = make_env(cfg)
        trainer = make_trainer(cfg, env)
        hp = Hyperparams.from_config(cfg.algo)
        state = trainer.init(jax.random.PRNGKey(0), hp)
        replay = full_replay(state.replay)
        learn = jax.jit(lambda learner, key: trainer.learn(learner, replay, key, hp)[0])
        first, best, _ = timed(learn, state.learner, jax.random.PRNGKey(2))
        rows.append({"algo": cfg.algo.name, "batch": batch, "hidden": "-".join(map(str, cfg.algo.hidden_sizes)),
                     "phases": trainer.num_phases, "compile_s": first - best,
                     "updates_per_s": args.updates / best})
    report("C-MSAC gradient updates per second (2 agents x phases x twin critics)", rows, args.out)


if __name__ == "__main__":
    cli.run(main)
