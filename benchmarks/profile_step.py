r"""Where one training iteration's time goes, at the sizes of a real config.

Each part of `training.iteration` is compiled on its own as a `lax.scan` of `--iterations`
repeats at the config's sizes (num_envs copies, G updates of batch_size, the real buffer
capacity), and timed after a warm-up call; the last row is the real training iteration
(`run_chunk` / chunk_iterations). The parts' sum against the whole shows what fusing them in
one program saves or costs.

  physics        n_substeps of mjx.step with the anchor forces, num_envs copies
  ik             the arms' DLS steps towards the anchors, num_envs copies
  env_step       the full env step (physics + IK + rewards, terminations, observations)
  reset          num_envs resets and the where-on-done select
  act            the actors' sampled actions for num_envs observations
  replay_insert  one env step's num_envs rows written into the buffer
  estimate_J     the J_k estimate (m reset states, both agents, every phase) once
  updates        G gradient updates (sample, J_k, phase selection, critics, actors, alphas, targets)
  iteration      the real training iteration

  python benchmarks/profile_step.py --config configs/paper_ellipse_cmsac.yaml \
      --out runs/bench/profile_step.json

`--runs R` times every part for R runs at once, vmapped as a sweep's program runs them (each run's
carry is a copy of one run's, and the buffer the updates sample is one, shared; the iteration row is
`vmap(chunk)` of R runs with their own seeds and buffers): set it beside `--runs 1` in one call to see
which parts a sweep's scaling loses in.
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp

import cli
from common import report, run_copies, scan_repeats, trainer_for


def timed_scan(body, carry, iterations: int) -> float:
    """Seconds per repeat of `body` (carry -> carry) inside one compiled scan."""
    run = scan_repeats(body, iterations)
    jax.block_until_ready(run(carry))
    best = float("inf")
    for _ in range(2):
        t = time.perf_counter()
        jax.block_until_ready(run(carry))
        best = min(best, time.perf_counter() - t)
    return best / iterations


# every part the profile can time, in its table's order
PARTS = ("physics", "ik", "env_step", "reset", "act", "replay_insert", "estimate_J", "updates")


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--iterations", type=cli.positive, default=50, help="repeats of each part in its timed scan")
    ap.add_argument("--parts", default=None, help="comma-separated subset of the parts to time")
    ap.add_argument("--runs", type=cli.positive, default=1,
                    help="time every part for this many runs at once, vmapped as in a sweep (default 1: no vmap)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    wanted = args.parts.split(",") if args.parts else list(PARTS)
    unknown = sorted(set(wanted) - set(PARTS))
    if unknown:  # before the setup (about 20 s on a CPU) that the parts need
        ap.error(f"--parts: unknown {unknown}; choose from {', '.join(PARTS)}")
    from cmsac_jax.acting import where_copies
    from cmsac_jax.phases import estimate_returns
    from cmsac_jax.replay import Transition, insert

    cfg, env, trainer, hp = trainer_for(args.config, args.set)
    n, k = cfg.train.num_envs, args.iterations
    state = jax.block_until_ready(trainer.init(jax.random.PRNGKey(0), hp))
    # a full buffer: sampling sees its real size
    replay = state.replay.replace(size=jnp.asarray(state.replay.capacity, jnp.int32))
    state = state.replace(replay=replay)
    es = state.env_state
    force = env.config.action_scale * 0.1 * jnp.ones((n, 4, 3))
    action = jnp.zeros((n, env.action_size))
    key = jax.random.PRNGKey(1)

    def physics(c):
        return jax.vmap(env.physics_step)(c, force)

    def ik(c):
        return jax.vmap(env.follow_anchors)(c, es.pipeline_state.data.qpos)

    def env_step(c):
        return jax.vmap(env.step)(c, action)

    def reset(c):
        st, key = c
        key, sub = jax.random.split(key)
        fresh = jax.vmap(env.reset)(jax.random.split(sub, n))
        done = st.obs[:, 0] > 1e9  # data-dependent, never true
        return where_copies(done, fresh, st), key

    def act(c):  # the params in the carry: with --runs, each run acts with its own
        obs, key, params = c
        key, sub = jax.random.split(key)
        a = trainer.policy(params, obs, sub)
        return obs + 1e-9 * jnp.sum(a), key, params

    def replay_insert(c):
        rep, x = c
        t = Transition(obs=es.obs + x, action=action, phase_rewards=jnp.zeros((n, trainer.num_phases)),
                       next_obs=es.obs, terminated=jnp.zeros(n), valid=jnp.ones(n))
        rep = insert(rep, t)
        return rep, x + 1.0

    init_obs = jax.vmap(env.reset)(jax.random.split(key, cfg.algo.num_init_states)).obs

    def estimate(c):
        lr, key = c
        key, sub = jax.random.split(key)
        j = estimate_returns(trainer.nets, lr.critic_params, lr.actor_params, init_obs, sub)
        lr = lr.replace(log_alpha=lr.log_alpha + 1e-9 * jnp.sum(j))
        return lr, key

    def updates(c):
        lr, key = c
        key, sub = jax.random.split(key)
        return trainer.learn(lr, state.replay, sub, hp)[0], key

    parts = {
        "physics": (physics, es.pipeline_state.data, "num_envs copies, n_substeps mjx.step"),
        "ik": (ik, es.pipeline_state.arm_qpos, "num_envs copies"),
        "env_step": (env_step, es, "physics + IK + rewards/terms/obs"),
        "reset": (reset, (es, key), "num_envs resets + select"),
        "act": (act, (es.obs, key, state.learner.actor_params), "num_envs actions"),
        "replay_insert": (replay_insert, (state.replay, jnp.zeros(())), "num_envs rows"),
        "estimate_J": (estimate, (state.learner, key), "once"),
        "updates": (updates, (state.learner, key), "G updates"),
    }
    assert tuple(parts) == PARTS, "PARTS names every part, in order"
    runs = args.runs
    rows = []
    for name in wanted:
        body, carry, what = parts[name]
        if runs > 1:  # R copies of the part's carry (made for this part alone), the body vmapped over them
            body, carry = jax.vmap(body), run_copies(carry, runs)
        ms = 1e3 * timed_scan(body, carry, k)
        rows.append({"part": name, "what": what, "ms_per_iteration": ms})
        print(f"{name:14s} {ms:9.3f} ms", flush=True)
        del carry

    if runs > 1:
        del parts, state, replay, es
        state = jax.jit(jax.vmap(trainer.init, in_axes=(0, None)))(jax.random.split(jax.random.PRNGKey(0), runs), hp)
        # full buffers, as the one run's row has
        state = state.replace(replay=state.replay.replace(size=jnp.full((runs,), cfg.train.buffer_capacity, jnp.int32)))
        compiled = jax.jit(jax.vmap(trainer.chunk), donate_argnums=0).lower(state).compile()
    else:
        compiled = trainer.run_chunk.lower(state).compile()
    state, m = compiled(state)
    jax.block_until_ready(m)
    t = time.perf_counter()
    state, m = compiled(state)
    jax.block_until_ready(m)
    whole = 1e3 * (time.perf_counter() - t) / cfg.train.chunk_iterations
    rows.append({"part": "iteration", "what": "the real training iteration", "ms_per_iteration": whole})
    for r in rows:
        r["fraction_of_iteration"] = r["ms_per_iteration"] / whole
    report(f"one training iteration{f' of {runs} runs at once' if runs > 1 else ''}: {cfg.algo.name}, {n} envs, "
           f"G={cfg.train.updates_per_step}, "
           f"batch {cfg.algo.batch_size}, capacity {cfg.train.buffer_capacity:,}", rows, args.out)


if __name__ == "__main__":
    cli.run(main)
