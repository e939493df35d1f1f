"""How big XLA makes one gradient update: matrix products and fusions (kernels, on a GPU) in the
compiled program of a single update, per variant of the learner. A proxy that needs no timing:
on a GPU the update is bound by its number of small kernels, not by arithmetic.

Each --variant is NAME or NAME:key=value,key=value (config keys with --set syntax).

  python benchmarks/program_size.py --config configs/paper_ellipse_cmsac.yaml \
      --variant default --variant shared:algo.actor_pass=shared --out runs/bench/program_size.json
"""

from __future__ import annotations

import argparse
import gzip
import os
import re

import jax

from common import load_config, make_env, report


def count_ops(hlo: str) -> dict:
    """Dot instructions anywhere (fused or not) and fusion instructions, in optimized HLO text."""
    return {"dots": len(re.findall(r"\bdot\(", hlo)), "fusions": len(re.findall(r"\bfusion\(", hlo))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--variant", action="append", default=None,
                    help="NAME or NAME:key=value,key=value (repeatable; default: default)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--hlo-dir", default=None,
                    help="also write each variant's optimized HLO there, as NAME.hlo.txt.gz")
    args = ap.parse_args()
    from cmsac_jax.training import Hyperparams, make_trainer

    variants = []
    for v in args.variant or ["default"]:
        name, _, sets = v.partition(":")
        variants.append((name, [s for s in sets.split(",") if s]))
    rows = []
    for name, sets in variants:
        cfg = load_config(args.config, args.set + sets + ["train.updates_per_step=1", "train.buffer_capacity=1000",
                                                          "train.num_envs=4"])
        trainer = make_trainer(cfg, make_env(cfg))
        hp = Hyperparams.from_config(cfg.algo)
        state = trainer.init(jax.random.PRNGKey(0), hp)
        learn = jax.jit(lambda learner, key: trainer.learn(learner, state.replay, key, hp)[0])
        hlo = learn.lower(state.learner, jax.random.PRNGKey(1)).compile().as_text()
        if args.hlo_dir:
            os.makedirs(args.hlo_dir, exist_ok=True)
            with gzip.open(os.path.join(args.hlo_dir, f"{name}.hlo.txt.gz"), "wt") as f:
                f.write(hlo)
        rows.append({"variant": name, "sets": " ".join(sets) or "-", **count_ops(hlo)})
    report("ops in the compiled program of one update", rows, args.out)


if __name__ == "__main__":
    main()
