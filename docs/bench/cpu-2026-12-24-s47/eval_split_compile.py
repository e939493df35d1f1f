"""The in-training evaluation with train.eval_trajectories=[square,triangle], compiled as one program
(`trainer.evaluate`) against its two parts as programs of their own (`trainer.eval_parts`: the training
path's rollout and the variants' rollout), one after the other and side by side in two threads, as the
runner compiles its programs. The paper config's networks and path, 64 copies, 10 evaluation episodes,
the compilation cache off; one process per mode, on this CPU:

  for m in merged each parallel; do python docs/bench/cpu-2026-12-24-s47/eval_split_compile.py $m; done
"""
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../..")
sys.path[:0] = [root, os.path.join(root, "benchmarks")]
os.environ["CMSAC_COMPILE_CACHE"] = "off"
import jax  # noqa: E402

import train  # noqa: E402
from common import load_config, make_env  # noqa: E402
from cmsac_jax.training import Hyperparams  # noqa: E402

mode = sys.argv[1]
paths = sys.argv[2] if len(sys.argv) > 2 else "square,triangle"
sets = ["train.num_envs=64", "train.buffer_capacity=10000", "train.eval_episodes=10", f"train.eval_trajectories=[{paths}]"]
cfg = load_config("configs/paper_ellipse_cmsac.yaml", sets)
trainer = train.trainer_factory(cfg)(cfg, make_env(cfg))
state = jax.eval_shape(trainer.init, jax.random.PRNGKey(0), Hyperparams.from_config(cfg.algo))
key = jax.random.PRNGKey(1)
compile_one = lambda f: (lambda t: (f.lower(state, key).compile(), time.perf_counter() - t)[1])(time.perf_counter())
t = time.perf_counter()
if mode == "merged":
    print(f"{paths}: merged, one program: {compile_one(trainer.evaluate):.1f} s")
elif mode == "each":
    each = [compile_one(jax.jit(p)) for p in trainer.eval_parts]
    print(f"{paths}: parts one after the other: " + ", ".join(f"{s:.1f} s" for s in each) + f"; {time.perf_counter() - t:.1f} s in all")
elif mode == "parallel":
    with ThreadPoolExecutor(len(trainer.eval_parts)) as pool:
        each = list(pool.map(compile_one, [jax.jit(p) for p in trainer.eval_parts]))
    print(f"{paths}: parts side by side: " + ", ".join(f"{s:.1f} s" for s in each) + f"; {time.perf_counter() - t:.1f} s in all")
