"""How far the tray and ball move from a converged contact solve when the MJX solver gets fewer
iterations: the lever "MJX solver iterations" measured, not assumed.

From `--copies` states spread over the task (reset states driven `--warmup` control steps by
random forces around hover), every setting and a reference (`--ref`, iterations and line-search
iterations, run to convergence) take the same `--steps` control steps under the same random
forces. Reported per setting, over the copies whose ball stayed finite and on the tray (inside
the edge margin) all along in the reference:

  ball_drift_mm     ball position in the tray frame after --steps control steps, mean error (mm)
  ball_drift_max_mm the same, largest over copies (mm)
  tray_drift_mm     tray position after --steps control steps, mean error (mm)
  steps_per_s       control steps/s of the physics alone (`env.physics_step`) on these states

  python benchmarks/solver_accuracy.py --out runs/bench/solver_accuracy.json
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp

import cli
from common import report


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--settings", default="4/8,3/6,2/4,2/3,1/4", help="iterations/ls_iterations, comma-separated")
    ap.add_argument("--ref", default="50/50", help="the converged reference solve, iterations/ls_iterations")
    ap.add_argument("--copies", type=cli.positive, default=256, help="states compared (env copies)")
    ap.add_argument("--warmup", type=cli.nonnegative, default=25,
                    help="control steps under random forces that spread the states before the test")
    ap.add_argument("--steps", type=cli.positive, default=25, help="control steps that every setting takes from those states")
    ap.add_argument("--noise", type=float, default=0.05, help="random force around hover, in action units")
    ap.add_argument("--seed", type=int, default=0, help="seed of the reset states and the forces")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    import envs
    from brax import math as bmath

    def make(setting: str):
        it, ls = setting.split("/")
        return envs.make("tray_balance", trajectory="ellipse", solver_iterations=int(it), ls_iterations=int(ls))

    ref_env = make(args.ref)
    cfg, n = ref_env.config, args.copies
    up = (cfg.tray_mass + cfg.ball_mass) * 9.81 / 4 / cfg.action_scale
    hover = jnp.tile(jnp.array([0.0, 0.0, up]), (4, 1))  # (4, 3) action units

    def forces(key, steps):
        noise = jax.random.uniform(key, (steps, n, 4, 3), minval=-1.0, maxval=1.0)
        return cfg.action_scale * (hover + args.noise * noise)

    def ball_in_tray(qpos):
        """(..., 3) the ball's centre in the tray frame, from (..., nq) qpos."""
        rot = bmath.quat_to_3x3(qpos[3:7])
        return rot.T @ (qpos[7:10] - qpos[0:3])

    ball_in_tray = jax.vmap(jax.vmap(ball_in_tray))  # over (steps, copies)

    def rollout(env):
        def run(data, f):
            def body(d, fk):
                d = jax.vmap(env.physics_step)(d, fk)
                return d, d
            return jax.lax.scan(body, data, f)[1]
        return jax.jit(run)

    k_reset, k_warm, k_test = jax.random.split(jax.random.PRNGKey(args.seed), 3)
    start = jax.vmap(ref_env.reset)(jax.random.split(k_reset, n)).pipeline_state.data
    warm = rollout(ref_env)(start, forces(k_warm, args.warmup))
    data = jax.tree.map(lambda x: x[-1], warm)  # diverse states
    f = forces(k_test, args.steps)

    rows, ref, keep = [], None, None
    for s in [args.ref] + args.settings.split(","):
        run = rollout(make(s))
        out = jax.block_until_ready(run(data, f))
        t = time.perf_counter()
        out = jax.block_until_ready(run(data, f))
        elapsed = time.perf_counter() - t
        pos = ball_in_tray(out.qpos)  # (steps, copies, 3)
        if ref is None:  # the first setting is the reference
            ref, ref_pos = out, pos
            alive = jnp.all(jnp.isfinite(out.qpos[-1]), axis=-1)
            on_tray = jnp.all(jnp.max(jnp.abs(pos[..., :2]), axis=-1) < cfg.tray_half - cfg.edge_margin, axis=0)
            keep = alive & on_tray
            print(f"{int(jnp.sum(keep))} of {n} copies kept the ball on the tray in the reference", flush=True)
        drift = jnp.linalg.norm(pos[-1] - ref_pos[-1], axis=-1)
        tray = jnp.linalg.norm(out.qpos[-1, :, 0:3] - ref.qpos[-1, :, 0:3], axis=-1)
        w = keep.astype(jnp.float32)
        mean = lambda x: float(jnp.sum(x * w) / jnp.maximum(jnp.sum(w), 1))
        mx = lambda x: float(jnp.max(jnp.where(keep, x, 0.0)))
        rows.append({"setting": s, "ball_drift_mm": 1e3 * mean(drift), "ball_drift_max_mm": 1e3 * mx(drift),
                     "tray_drift_mm": 1e3 * mean(tray),
                     "steps_per_s": n * args.steps / elapsed})
        print(rows[-1], flush=True)
    report(f"MJX solver iterations/ls_iterations vs {args.ref}: {int(jnp.sum(keep))} of {n} copies "
           f"(ball kept on the tray), {args.steps} control steps",
           rows, args.out, {"copies_kept": int(jnp.sum(keep))})


if __name__ == "__main__":
    cli.run(main)
