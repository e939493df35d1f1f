"""Trains the multi-device scenarios of test_parallel.py on CPU virtual devices.

Run as `python tests/parallel_worker.py OUT` with XLA_FLAGS=--xla_force_host_platform_device_count=4
set before jax starts (test_parallel.py does this in a subprocess, so the rest of the suite
keeps one device). Writes OUT/results.json (metrics rows, state layouts) and OUT/actors.npz
(final actor parameters), one entry per scenario:

  alone_d1    a single run on 1 device (the reference)
  alone_d4    the same run, data-parallel over 4 devices
  sweep_d1    a 2-seed sweep on 1 device
  sweep_d4    the same sweep on 4 devices: runs split over 2, env copies and replay over 2
  resume_d2   alone_d4 stopped after 2 of its 4 chunks, resumed on 2 devices
  resume_d1   the same, resumed on 1 device
"""

import json
import os
import shutil
import sys

import jax
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from cmsac_jax import config as config_lib  # noqa: E402
from cmsac_jax.runner import WALL_CLOCK_KEYS, train_run  # noqa: E402
from cmsac_jax.sweep import train_sweep  # noqa: E402
from cmsac_jax.toy import ToyLiftTilt  # noqa: E402
from cmsac_jax.training import Hyperparams, make_trainer  # noqa: E402
from test_sweep import TINY  # noqa: E402

SEEDS = [5, 6]  # TINY trains seed 5
STOP_AT = 320  # alone_d4 checkpoints at 320 and 640 (TINY: 4 chunks of 160 env steps)


def layout(state) -> dict:
    """Field -> (spec, number of devices holding a shard) of a few representative leaves."""
    leaves = {"env_state.obs": state.env_state.obs, "episode_return": state.episode_return,
              "replay.data.obs": state.replay.data.obs, "replay.position": state.replay.position,
              "learner.log_alpha": state.learner.log_alpha, "rng": state.rng}
    return {k: [str(tuple(x.sharding.spec)), len(x.sharding.device_set), list(x.sharding.shard_shape(x.shape))]
            for k, x in leaves.items()}


def main(out: str) -> None:
    assert jax.device_count() == 4, "run with XLA_FLAGS=--xla_force_host_platform_device_count=4"
    results, actors = {}, {}

    def record(name, result):
        strip = lambda rows: [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in rows]
        results[name] = {"rows": [strip(r.rows) for r in result.runs], "layout": layout(result.state)}
        for i, leaf in enumerate(jax.tree.leaves(result.state.learner.actor_params)):
            actors[f"{name}/{i}"] = np.asarray(leaf)

    def run(name, devices, resume=False):
        cfg = config_lib.load(None, TINY + [f"train.devices={devices}"])
        record(name, train_run(cfg, ToyLiftTilt(), os.path.join(out, name), make_trainer, Hyperparams.from_config,
                               resume=resume, progress=False, plot=False))

    def sweep(name, devices):
        cfg = config_lib.load(None, TINY + [f"train.devices={devices}", f"sweep.seed={SEEDS}"])
        record(name, train_sweep(cfg, ToyLiftTilt(), os.path.join(out, name), make_trainer, Hyperparams.from_config,
                                 progress=False, plot=False))

    run("alone_d1", 1)
    run("alone_d4", 4)
    sweep("sweep_d1", 1)
    sweep("sweep_d4", 4)
    for devices in (2, 1):
        # alone_d4 as it stood after chunk 2: its later checkpoint and metrics lines are dropped.
        name = f"resume_d{devices}"
        shutil.copytree(os.path.join(out, "alone_d4"), os.path.join(out, name))
        for step in os.listdir(os.path.join(out, name, "checkpoints")):
            if step.isdigit() and int(step) > STOP_AT:
                shutil.rmtree(os.path.join(out, name, "checkpoints", step))
        run(name, devices, resume=True)

    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f)
    np.savez(os.path.join(out, "actors.npz"), **actors)


if __name__ == "__main__":
    main(sys.argv[1])
