"""Shared helpers for the benchmarks: config loading, timing, tables and JSON output."""

from __future__ import annotations

import json
import os
import platform
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from cmsac_jax import gpu_graphs  # noqa: E402

gpu_graphs.enable()  # what train.py runs with (CMSAC_GPU_GRAPHS=off: without the graphs)

import jax  # noqa: E402


def machine() -> dict:
    dev = jax.devices()[0]
    return {"platform": dev.platform, "device": getattr(dev, "device_kind", str(dev)), "jax": jax.__version__,
            "host": platform.node(), "cpus": os.cpu_count()}


def load_config(path: str, sets: list[str]):
    import envs
    from cmsac_jax import config as config_lib

    raw = config_lib.load_raw(path, sets)
    return config_lib.build(raw, envs.config_class(raw.get("env", {}).get("name", "tray_balance")))


def make_env(cfg):
    import envs

    return envs.from_config(cfg.env)


def trainer_for(path: str, sets: list[str]):
    """(cfg, env, trainer, hyperparams) of a config with --set overrides; updates start at once
    (train.learning_starts=0), so every timed chunk does its gradient updates."""
    from cmsac_jax.training import Hyperparams, make_trainer

    cfg = load_config(path, list(sets) + ["train.learning_starts=0"])
    env = make_env(cfg)
    return cfg, env, make_trainer(cfg, env), Hyperparams.from_config(cfg.algo)


def full_replay(replay):
    """`replay` filled with random rows, every one valid and none terminal: sampling and the
    losses see real shapes and values."""
    import jax.numpy as jnp

    data = jax.tree.map(lambda x: jax.random.uniform(jax.random.PRNGKey(1), x.shape, x.dtype), replay.data)
    data = data.replace(valid=jnp.ones_like(data.valid), terminated=jnp.zeros_like(data.terminated))
    return replay.replace(data=data, size=jnp.asarray(replay.capacity, jnp.int32))


def update_setup(path: str, sets: list[str], batch: int, updates_per_step: int):
    """`trainer_for`'s (cfg, env, trainer, hyperparams), then the initial state and a full replay
    (`full_replay`), for timing updates alone: the config at `batch` rows and `updates_per_step`,
    64 copies and a 100,000-row buffer."""
    cfg, env, trainer, hp = trainer_for(path, list(sets) + [
        f"algo.batch_size={batch}", f"train.updates_per_step={updates_per_step}", "train.buffer_capacity=100000",
        "train.num_envs=64"])
    state = trainer.init(jax.random.PRNGKey(0), hp)
    return cfg, env, trainer, hp, state, full_replay(state.replay)


def run_copies(tree, runs: int):
    """`runs` copies of every leaf of `tree` on a new leading axis: one run's carry for a part
    vmapped over R runs, as a sweep's program runs them (--runs of profile_step.py, kernel_profile.py)."""
    import jax.numpy as jnp

    return jax.tree.map(lambda x: jnp.broadcast_to(x, (runs, *jnp.shape(x))), tree)


def scan_repeats(body, repeats: int):
    """jit of `repeats` applications of `body` (carry -> carry) inside one `lax.scan`."""
    return jax.jit(lambda c: jax.lax.scan(lambda c, _: (body(c), None), c, None, length=repeats)[0])


def compiled(fn, args: tuple, gemm: str | None = None):
    """`fn` (jitted) compiled ahead for `args`, with every Triton GEMM fusion of this program alone
    at the tiling `gemm` (`cli.gemm_config`'s text proto, through XLA's
    `xla_gpu_override_gemm_autotuner`) or, for None, at the autotuner's choice."""
    options = None if gemm is None else {"xla_gpu_override_gemm_autotuner": gemm}
    return fn.lower(*args).compile(compiler_options=options)


def gemm_tiles(hlo: str) -> str | None:
    """The Triton GEMM fusions' tilings in a compiled program's text, most common first, as
    "TILE/STAGES/WARPS xCOUNT" (TILE: the output tile, e.g. 1x128x64 for a batched product), or None
    where there are none (a CPU). What a forced tiling (`compiled`'s gemm) really gave."""
    from collections import Counter

    tiles = Counter()
    for line in hlo.splitlines():
        if '"kind":"__triton_nested_gemm_fusion"' not in line and '"kind":"__triton_gemm"' not in line:
            continue
        field = lambda name: (re.search(rf'"{name}":"?(\d+)', line) or [None, "?"])[1]
        sizes = re.search(r'"output_tiles":\[\{"sizes":\[([^\]]*)\]', line)
        tile = ("x".join(re.findall(r"\d+", sizes[1])) if sizes
                else f"{field('block_m')}x{field('block_n')}x{field('block_k')}")
        tiles[f"{tile}/{field('num_stages')}/{field('num_warps')}"] += 1
    return ", ".join(f"{t} x{n}" for t, n in tiles.most_common()) or None


def timed(fn, *args, repeats: int = 3):
    """(first call seconds incl. compile, best later call seconds, last output)."""
    t = time.perf_counter()
    out = jax.block_until_ready(fn(*args))
    first = time.perf_counter() - t
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        out = jax.block_until_ready(fn(*args))
        best = min(best, time.perf_counter() - t)
    return first, best, out


def report(title: str, rows: list[dict], out: str | None, extra: dict | None = None) -> None:
    cols = list(dict.fromkeys(c for r in rows for c in r))  # every row's columns, first seen first
    cell = lambda v: f"{v:>16.4g}" if isinstance(v, float) else f"{'-' if v is None else v!s:>16}"
    print(f"\n{title}  ({machine()['device']})")
    print(" | ".join(f"{c:>16}" for c in cols))
    for r in rows:  # a row without a column (a scan that XLA unrolled has no loop body) prints "-"
        print(" | ".join(cell(r.get(c)) for c in cols))
    if out:
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        with open(out, "w") as f:
            json.dump({"title": title, "machine": machine(), "rows": rows, **(extra or {})}, f, indent=2)
