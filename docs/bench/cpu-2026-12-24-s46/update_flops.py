"""Floating-point operations of one C-MSAC update at the paper config (batch 512, 256-256 networks),
by XLA's cost analysis of the compiled update on this CPU. Its "bytes accessed" is left out: it counts
each replay gather's whole operand (the 100,000-row buffer), which a GPU's gather does not read.

  python docs/bench/cpu-2026-12-24-s46/update_flops.py
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../benchmarks"))
import jax  # noqa: E402

from common import update_setup  # noqa: E402

cfg, env, trainer, hp, state, replay = update_setup("configs/paper_ellipse_cmsac.yaml", [], 512, 1)
update = jax.jit(lambda learner, key: trainer.learn(learner, replay, key, hp)[0])
cost = update.lower(state.learner, jax.random.PRNGKey(0)).compile().cost_analysis()
cost = cost[0] if isinstance(cost, list) else cost
print(f"one update (G=1: its J_k estimate included), batch 512: {cost['flops'] / 1e9:.3f} GFLOP")
