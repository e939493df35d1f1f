r"""Control steps per second of the tray scene: plain MJX vs the full env.

(a) ``mjx_step``: ``mjx.step`` of the env's physics model, n_substeps per
    control step, a constant hover force, nothing else.
(b) ``env_step``: the full ``TrayBalance.step`` (anchor forces, physics, IK,
    rewards, termination, observations) with auto-reset by ``jnp.where`` on
    done, under random actions around hover.

Both run ``--steps`` control steps in one jitted ``lax.scan`` over a vmapped
batch, timed with ``block_until_ready`` after a warm-up call, in one process.

  python benchmarks/env_throughput.py --batch-sizes 64,1024,16384 --steps 200 \
      --out runs/env_throughput.json
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from cmsac_jax import gpu_graphs  # noqa: E402

gpu_graphs.enable()  # both sides of the ratio under train.py's flags (CMSAC_GPU_GRAPHS=off: without the graphs)

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
from mujoco import mjx  # noqa: E402

import envs  # noqa: E402

import cli


def hover(env) -> jax.Array:
    cfg = env.config
    up = (cfg.tray_mass + cfg.ball_mass) * 9.81 / 4 / cfg.action_scale
    return jnp.tile(jnp.array([0.0, 0.0, up]), 4)  # (12,)


def plain_mjx(env, batch: int, steps: int):
    data = jax.vmap(lambda _: env._data0)(jnp.arange(batch))
    qfrc = jnp.zeros(env.sys.nv).at[2].set((env.config.tray_mass + env.config.ball_mass) * 9.81)
    data = data.replace(qfrc_applied=jnp.broadcast_to(qfrc, data.qvel.shape))

    def control_step(d, _):
        d = jax.lax.fori_loop(
            0, env.config.n_substeps, lambda _, d: jax.vmap(mjx.step, (None, 0))(env.sys, d), d
        )
        return d, None

    run = jax.jit(lambda d: jax.lax.scan(control_step, d, None, length=steps)[0])
    return run, (data,)


def full_env(env, batch: int, steps: int):
    keys = jax.random.split(jax.random.PRNGKey(0), batch)
    first = jax.jit(jax.vmap(env.reset))(keys)
    base = hover(env)

    def control_step(carry, _):
        state, key = carry
        key, k = jax.random.split(key)
        action = base + 0.3 * jax.random.uniform(k, (batch, 12), minval=-1, maxval=1)
        state = jax.vmap(env.step)(state, action)
        done = state.done

        def reset_where(a, b):
            return jnp.where(done.reshape(done.shape + (1,) * (a.ndim - 1)), a, b)

        # Auto-reset the copies that are done back to their start state.
        ps = jax.tree.map(reset_where, first.pipeline_state, state.pipeline_state)
        obs = reset_where(first.obs, state.obs)
        info = dict(state.info, steps=jnp.where(done, 0.0, state.info["steps"]))
        return (state.replace(pipeline_state=ps, obs=obs, info=info), key), done

    def run(state, key):
        (state, _), dones = jax.lax.scan(control_step, (state, key), None, length=steps)
        return state, jnp.sum(dones)

    return jax.jit(run), (first, jax.random.PRNGKey(1))


def measure(make, env, batch, steps):
    run, args = make(env, batch, steps)
    t0 = time.perf_counter()
    jax.block_until_ready(run(*args))  # compile + warm-up
    compile_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    out = jax.block_until_ready(run(*args))
    elapsed = time.perf_counter() - t0
    result = dict(
        batch=batch,
        steps=steps,
        compile_plus_first_s=compile_s,
        seconds=elapsed,
        steps_per_s=batch * steps / elapsed,
    )
    if isinstance(out, tuple):
        result["episodes_ended"] = int(out[1])
    return result


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--batch-sizes", type=cli.counts, default="64,1024,16384", help="comma-separated env copies per row")
    ap.add_argument("--steps", type=cli.positive, default=200, help="timed control steps per row (one lax.scan)")
    ap.add_argument("--trajectory", default="ellipse", help="the target path the env follows (ellipse, s_curve, square, triangle)")
    ap.add_argument("--env-set", action="append", default=[], metavar="KEY=VALUE",
                    help="env config override, e.g. ik_iterations=1 (repeatable)")
    ap.add_argument("--out", default=None, help="write results as JSON here")
    args = ap.parse_args()
    batches = args.batch_sizes

    from cmsac_jax.config import ConfigError, parse_override

    overrides = {}
    for item in args.env_set:
        try:
            key, value = parse_override(item)
        except ConfigError:
            raise SystemExit(f"--env-set {item!r}: expected KEY=VALUE, e.g. --env-set ik_iterations=1") from None
        overrides[key] = value
    env = envs.make("tray_balance", trajectory=args.trajectory, **overrides)
    rows = []
    for batch in batches:
        for name, make in (("mjx_step", plain_mjx), ("env_step", full_env)):
            r = measure(make, env, batch, args.steps)
            r["kind"] = name
            rows.append(r)
            print(
                f"{name:9s} batch {batch:6d}: {r['steps_per_s']:12,.0f} control "
                f"steps/s  (compile+first {r['compile_plus_first_s']:.1f} s)",
                flush=True,
            )

    print(f"\n{'batch':>7} {'mjx_step/s':>14} {'env_step/s':>14} {'env/mjx':>8}")
    ratios = []  # the target's figure (env step / plain mjx.step), in the JSON as in the table
    for batch in batches:
        a = next(r for r in rows if r["batch"] == batch and r["kind"] == "mjx_step")
        b = next(r for r in rows if r["batch"] == batch and r["kind"] == "env_step")
        ratios.append({"batch": batch, "env_over_mjx": b["steps_per_s"] / a["steps_per_s"]})
        print(f"{batch:7d} {a['steps_per_s']:14,.0f} {b['steps_per_s']:14,.0f} {ratios[-1]['env_over_mjx']:8.2f}")

    if args.out:
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        meta = dict(
            device=str(jax.devices()[0]),
            backend=jax.default_backend(),
            jax=jax.__version__,
            python=platform.python_version(),
            n_substeps=env.config.n_substeps,
            dt=env.dt,
            trajectory=args.trajectory,
            env_overrides=overrides,
        )
        with open(args.out, "w") as f:
            json.dump(dict(meta=meta, results=rows, ratios=ratios), f, indent=2)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    cli.run(main)
