r"""Scaling of the real training loop over 1, 2 and 4 devices (cmsac_jax/parallel.py layouts).

Two rows per device count D, each timing the same number of chunks after a compiling call:

  data   one run, its env copies and replay rows split over D devices (one learner): env steps/s
         and updates/s. Strong scaling by default (the same train.num_envs on every D); --weak
         gives each device the config's copies and buffer (num_envs and buffer_capacity x D).
  sweep  --runs R independent runs, the run axis split over D devices (train.run_devices=D when
         it divides R): env steps/s summed over runs, and runs per hour, projected from the
         chunk time for the config's full length (no evaluation or checkpoints).

  python benchmarks/multi_device.py --config configs/paper_ellipse_cmsac.yaml --devices 1,2,4 \
      --runs 8 --chunks 2 --out runs/bench/multi_device.json

A quick check of the code path on CPU virtual devices (not a speed figure: they share cores):

  python benchmarks/multi_device.py --cpu-devices 4 --toy --runs 4 --chunks 1 \
      --set train.num_envs=64 --set train.buffer_capacity=8192
"""

from __future__ import annotations

import os
import time

import cli


def parse_args():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--devices", type=cli.counts, default="1,2,4", help="comma-separated device counts, one pair of rows each")
    ap.add_argument("--runs", type=cli.nonnegative, default=8, help="runs in the sweep rows (0: no sweep rows)")
    ap.add_argument("--chunks", type=cli.positive, default=2, help="timed chunks after the compiling one")
    ap.add_argument("--weak", action="store_true", help="num_envs and buffer_capacity per device, not in total")
    ap.add_argument("--toy", action="store_true", help="the toy task (cmsac_jax.toy) instead of the config's env")
    ap.add_argument("--cpu-devices", type=int, default=0, help="pretend the CPU is this many devices (a check)")
    ap.add_argument("--out", default=None)
    return ap.parse_args()


def time_loop(cfg, env, num_runs: int | None, chunks: int) -> dict:
    """Compile and time `chunks` chunks of one run (num_runs None) or a sweep of num_runs runs."""
    import jax

    from cmsac_jax import parallel
    from cmsac_jax.training import Hyperparams, make_trainer

    trainer = make_trainer(cfg, env)
    hp = Hyperparams.from_config(cfg.algo)
    batched = num_runs is not None
    mesh = parallel.make_mesh(cfg.train, num_runs)
    if batched:
        args = (jax.random.split(jax.random.PRNGKey(0), num_runs), parallel.repeat_runs(hp, num_runs))
    else:
        args = (jax.random.PRNGKey(0), hp)
    _, _, init, run_chunk, _ = parallel.compile_loop(mesh, trainer, batched, args)
    state = jax.block_until_ready(init(*args))
    t = time.perf_counter()
    compiled = run_chunk.lower(state).compile()
    state, m = compiled(state)
    jax.block_until_ready(m)
    first = time.perf_counter() - t
    t = time.perf_counter()
    for _ in range(chunks):
        state, m = compiled(state)
    jax.block_until_ready(m)
    dt = (time.perf_counter() - t) / chunks
    return {"mesh": "x".join(map(str, mesh.devices.shape)), "chunk_s": dt, "first_call_s": first}


def main():
    args = parse_args()
    if args.cpu_devices:
        # Must be set before jax starts: the device count is fixed then.
        os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") +
                                   f" --xla_force_host_platform_device_count={args.cpu_devices}").strip()
        os.environ["JAX_PLATFORMS"] = "cpu"
    import jax

    from common import load_config, make_env, report
    from cmsac_jax.run_dir import num_chunks

    device_counts = args.devices
    available = jax.device_count()
    if max(device_counts) > available:
        raise SystemExit(f"--devices {','.join(map(str, device_counts))}: only {available} device(s) visible")
    load = _toy_config if args.toy else (lambda sets: load_config(args.config, sets))
    base = load(args.set)
    env = _toy_env() if args.toy else make_env(base)
    rows = []
    for d in device_counts:
        sets = list(args.set) + ["train.learning_starts=0", f"train.devices={d}"]
        if args.weak:
            sets += [f"train.num_envs={base.train.num_envs * d}", f"train.buffer_capacity={base.train.buffer_capacity * d}"]
        for mode, runs in [("data", None)] + ([("sweep", args.runs)] if args.runs else []):
            # A sweep splits only its runs when they divide evenly; otherwise the default layout.
            cfg = load(sets + ([f"train.run_devices={d}"] if runs and runs % d == 0 else []))
            r = time_loop(cfg, env, runs, args.chunks)
            n, t = runs or 1, cfg.train
            rows.append({
                "mode": mode, "devices": d, "mesh": r["mesh"], "runs": n, "num_envs": t.num_envs,
                "chunk_s": r["chunk_s"], "first_call_s": r["first_call_s"],
                "env_steps_per_s": n * t.num_envs * t.chunk_iterations / r["chunk_s"],
                "updates_per_s": n * t.chunk_iterations * t.updates_per_step / r["chunk_s"],
                "runs_per_hour": n * 3600 / (num_chunks(cfg) * r["chunk_s"]),
            })
    for row in rows:
        first = next(b for b in rows if b["mode"] == row["mode"])
        row["speedup"] = row["env_steps_per_s"] / first["env_steps_per_s"]
    label = "toy task" if args.toy else f"{base.algo.name} on {base.env.name}"
    note = "CPU virtual devices: a check of the code path, not a speed figure" if args.cpu_devices else None
    report(f"multi-device scaling: {label}, {'weak' if args.weak else 'strong'} scaling, "
           f"G={base.train.updates_per_step}, batch {base.algo.batch_size}", rows, args.out,
           {"weak": args.weak, "note": note, "device_count": available})
    if note:
        print(note)


def _toy_config(sets):
    from cmsac_jax import config as config_lib

    return config_lib.load(None, sets)


def _toy_env():
    from cmsac_jax.toy import ToyLiftTilt

    return ToyLiftTilt()


if __name__ == "__main__":
    cli.run(main)
