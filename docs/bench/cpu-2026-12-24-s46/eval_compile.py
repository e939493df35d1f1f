"""How long train.py's in-training evaluation program takes to compile with train.eval_trajectories
(the unseen paths evaluated while training), on this CPU: the paper config's networks and path, 64
copies, 10 evaluation episodes, the compilation cache off; one process per setting.

  for w in none square triangle square,triangle; do python docs/bench/cpu-2026-12-24-s46/eval_compile.py $w; done
"""
import os
import sys
import time

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../..")
sys.path[:0] = [root, os.path.join(root, "benchmarks")]
os.environ["CMSAC_COMPILE_CACHE"] = "off"
import jax  # noqa: E402

import train  # noqa: E402
from common import load_config, make_env  # noqa: E402
from cmsac_jax.training import Hyperparams  # noqa: E402

which = sys.argv[1]
sets = ["train.num_envs=64", "train.buffer_capacity=10000", "train.eval_episodes=10"]
cfg = load_config("configs/paper_ellipse_cmsac.yaml", sets + ([f"train.eval_trajectories=[{which}]"] * (which != "none")))
trainer = train.trainer_factory(cfg)(cfg, make_env(cfg))
state = jax.eval_shape(trainer.init, jax.random.PRNGKey(0), Hyperparams.from_config(cfg.algo))
t = time.perf_counter()
lowered = trainer.evaluate.lower(state, jax.random.PRNGKey(1))
t1 = time.perf_counter()
lowered.compile()
print(f"eval_trajectories={which}: trace and lower {t1 - t:.1f} s, compile {time.perf_counter() - t1:.1f} s")
