"""Generic rollouts of vmapped env copies under a policy, shared by training-time evaluation and
`evaluate.py`. Knows only the env contract (see `toy.py`)."""

from __future__ import annotations

from typing import Callable, Optional

import jax
import jax.numpy as jnp
from brax.envs.base import Env, State
from flax import struct

# (obs (num_copies, obs_size), key) -> actions (num_copies, action_size)
PolicyFn = Callable[[jax.Array, jax.Array], jax.Array]


@struct.dataclass
class RolloutResult:
    phase_returns: jax.Array  # (num_copies, num_phases) sum_t r_k over alive steps
    metric_sums: dict  # name -> (num_copies,) sum_t metric over alive steps
    length: jax.Array  # int32 (num_copies,) steps before (and including) termination
    done: jax.Array  # bool (num_copies,) the episode ended (termination or truncation) within num_steps
    terminated: jax.Array  # bool (num_copies,) it ended by termination (not truncation)
    alive: jax.Array  # float (num_steps, num_copies) 1.0 where the step counted
    states: Optional[State] = None  # the state_copies' env states after every step, leaves
    # (num_steps, len(state_copies), ...)


def where_copies(cond: jax.Array, a, b):
    """Leafwise where with a per-copy condition broadcast over trailing axes."""

    def pick(x, y):
        return jnp.where(cond.reshape(cond.shape + (1,) * (x.ndim - cond.ndim)), x, y)

    return jax.tree.map(pick, a, b)


def rollout(
    env: Env,
    policy_fn: PolicyFn,
    reset_states: State,
    num_steps: int,
    key: jax.Array,
    state_copies: tuple[int, ...] = (),
) -> RolloutResult:
    """Runs `num_steps` steps of every copy in `reset_states` (leaves (num_copies, ...)).

    The caller builds (and may modify) the reset states, e.g. `jax.vmap(env.reset)(keys)` with
    some `info` entry overwritten. There is no auto-reset: once a copy's episode is done its
    later steps count as zero, and it is frozen at its last pre-termination state (so a
    diverged copy cannot produce NaNs). Deterministic given `key` (passed, split per step, to
    `policy_fn`). The states of the copies listed in `state_copies` after every step are returned
    (video).
    """
    num_copies = reset_states.done.shape[0]
    num_phases = reset_states.info["phase_rewards"].shape[-1]

    def body(carry, step_key):
        state, alive, terminated, returns, metric_sums, length = carry
        action = policy_fn(state.obs, step_key)
        stepped = jax.vmap(env.step)(state, action)
        count = alive > 0
        returns = returns + jnp.where(count[:, None], stepped.info["phase_rewards"], 0.0)
        metric_sums = {k: metric_sums[k] + jnp.where(count, v, 0.0) for k, v in stepped.metrics.items()}
        length = length + count.astype(jnp.int32)
        terminated = terminated | (count & (stepped.done > 0) & (stepped.info["truncation"] == 0))
        still_alive = alive * (1.0 - stepped.done)
        next_state = where_copies(still_alive > 0, stepped, state)
        kept = jax.tree.map(lambda x: x[jnp.asarray(state_copies)], stepped) if state_copies else None
        return (next_state, still_alive, terminated, returns, metric_sums, length), (alive, kept)

    init = (
        reset_states,
        jnp.ones((num_copies,), jnp.float32),
        jnp.zeros((num_copies,), bool),
        jnp.zeros((num_copies, num_phases), jnp.float32),
        {k: jnp.zeros((num_copies,), jnp.float32) for k in reset_states.metrics},
        jnp.zeros((num_copies,), jnp.int32),
    )
    (_, final_alive, terminated, returns, metric_sums, length), (alive, states) = jax.lax.scan(
        body, init, jax.random.split(key, num_steps)
    )
    return RolloutResult(
        phase_returns=returns, metric_sums=metric_sums, length=length,
        done=final_alive == 0, terminated=terminated, alive=alive, states=states,
    )
