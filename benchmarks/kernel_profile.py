r"""Which device kernels one part of the training iteration launches, and how long each takes.

Traces `--repeats` repeats of a part inside one compiled scan with `jax.profiler`, reads the
trace back (`jax.profiler.ProfileData`) and groups the device events by kernel name:
launches per repeat, total microseconds per repeat and share of the busy time. On a GPU these
are the CUDA kernels (and copies) of the device plane; on a CPU, the XLA thunks that hold no
other thunk (a while loop's own event spans its body's, so only the body's are counted).

  updates    one iteration's G gradient updates (trainer.learn) on a full buffer at the config's
             sizes; figures are per update (the iteration's one draw of J_k reset states included)
  env_step   the full env step of num_envs copies; figures are per step

  python benchmarks/kernel_profile.py --part updates --config configs/paper_ellipse_cmsac.yaml \
      --out runs/bench/kernels_updates.json

On a GPU, run it with CMSAC_GPU_GRAPHS=off (without the CUDA graphs; the same program). Under the
concurrent CUDA graphs that train.py uses by default, the profiler sees the graphs' few ungraphed
events and not the kernels inside them (about 2 events an update on an H100 in session 48), so its
table is not the part's.

`--runs R` traces the part for R runs at once, vmapped as a sweep's program runs them (each run's
carry a copy of one run's; the updates of every run sample one shared buffer, where a sweep's runs
each gather from their own); the figures are then per update, or step, of all R runs together.
"""

from __future__ import annotations

import collections
import glob
import os
import shutil
import tempfile

import jax
import jax.numpy as jnp

import cli
from common import report, run_copies, scan_repeats, trainer_for


def device_events(trace_dir: str):
    """(name, duration_us) of every device kernel/copy event in the newest trace under trace_dir."""
    from jax.profiler import ProfileData

    path = sorted(glob.glob(os.path.join(trace_dir, "**", "*.xplane.pb"), recursive=True))[-1]
    data = ProfileData.from_file(path)
    gpu = [p for p in data.planes if p.name.startswith("/device:GPU")]
    events = []
    if gpu:
        for line in gpu[0].lines:
            if "stream" not in line.name.lower() or "xla ops" in line.name.lower():
                continue
            for e in line.events:
                # the kernel's own name: inside a command buffer (CUDA graph) hlo_op names the graph
                events.append((e.name[:80], e.duration_ns / 1e3))
    else:
        for plane in data.planes:
            for line in plane.lines:
                thunks = [(e.start_ns, e.end_ns, str(op)) for e in line.events
                          if (op := dict(e.stats).get("hlo_op")) is not None and not e.name.startswith("end:")]
                events += leaf_thunks(thunks)
    return events


def traced_events(fn, *args):
    """device_events of one call of fn(*args), after a first call that compiles it; the trace is
    read into the list and removed, so nothing is left behind in /tmp."""
    jax.block_until_ready(fn(*args))
    trace_dir = tempfile.mkdtemp(prefix="kernel_profile_")
    try:
        with jax.profiler.trace(trace_dir):
            jax.block_until_ready(fn(*args))
        return device_events(trace_dir)
    finally:
        shutil.rmtree(trace_dir, ignore_errors=True)


def leaf_thunks(thunks):
    """(name, duration_us) of the thunks of one CPU thread that hold no other thunk.

    A while (or conditional, or call) thunk spans the thunks of its body that ran on the same
    thread, so counting it too would count that time twice; its body's thunks on other threads
    are on their own lines."""
    thunks = sorted(thunks, key=lambda t: (t[0], -t[1]))
    return [(name, (end - start) / 1e3) for i, (start, end, name) in enumerate(thunks)
            if i + 1 == len(thunks) or thunks[i + 1][0] >= end]


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--part", choices=("updates", "env_step"), default="updates",
                    help="the part of the iteration to trace (see above)")
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--repeats", type=cli.positive, default=10, help="repeats of the part in the traced scan")
    ap.add_argument("--runs", type=cli.positive, default=1,
                    help="trace the part for this many runs at once, vmapped as in a sweep (default 1: no vmap)")
    ap.add_argument("--top", type=cli.positive, default=40, help="kernels printed, longest first (the JSON keeps all)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    cfg, env, trainer, hp = trainer_for(args.config, args.set)
    state = jax.block_until_ready(trainer.init(jax.random.PRNGKey(0), hp))
    replay = state.replay.replace(size=jnp.asarray(state.replay.capacity, jnp.int32))

    if args.part == "updates":
        def body(c):
            lr, key = c
            key, sub = jax.random.split(key)
            return trainer.learn(lr, replay, sub, hp)[0], key
        carry = (state.learner, jax.random.PRNGKey(1))
    else:
        action = jnp.zeros((cfg.train.num_envs, env.action_size))
        body = lambda s: jax.vmap(env.step)(s, action)
        carry = state.env_state

    if args.runs > 1:  # R copies of the carry, the body vmapped over them
        body, carry = jax.vmap(body), run_copies(carry, args.runs)

    events = traced_events(scan_repeats(body, args.repeats), carry)
    per = args.repeats * (cfg.train.updates_per_step if args.part == "updates" else 1)
    by_op = collections.defaultdict(lambda: [0, 0.0])
    for name, us in events:
        by_op[name][0] += 1
        by_op[name][1] += us
    busy = sum(us for _, us in events)
    rows = [{"op": name, "launches": n / per, "us": us / per, "share": us / max(busy, 1e-9)}
            for name, (n, us) in sorted(by_op.items(), key=lambda kv: -kv[1][1])]
    unit = ("update" if args.part == "updates" else "step") + (f" of {args.runs} runs" if args.runs > 1 else "")
    total = {"unit": unit, "launches": len(events) / per, "busy_us": busy / per, "ops": len(by_op)}
    print(f"{args.part}: {total['launches']:.1f} device events and {total['busy_us']:.1f} us busy per {unit}, "
          f"{len(by_op)} distinct ops")
    report(f"device kernels per {unit} ({cfg.algo.name}, batch {cfg.algo.batch_size}, "
           f"{cfg.train.num_envs} envs)", rows[: args.top], args.out, {"total": total, "all_ops": rows})


if __name__ == "__main__":
    cli.run(main)
