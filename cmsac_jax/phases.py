"""C-MSAC phases (paper Sec. 4.3): thresholds (Eq. 5), return estimates (Eq. 6), selection (Eq. 7).

Phases 0..n-2 are constraints J_{i,k} >= d_k; phase n-1 is the final objective. Nothing here
assumes n = 2. MSAC is the degenerate case n = 1: `select_phase` always returns 0.
"""

from __future__ import annotations

from typing import Literal

import jax
import jax.numpy as jnp

from cmsac_jax.networks import Networks, Params, join_agents, split_agents


def constraint_threshold(constraint_reward: jax.Array, gamma: jax.Array, horizon: int) -> jax.Array:
    """d = sum_{t<T} gamma^t r0 = r0 (1 - gamma^T) / (1 - gamma) (Eq. 5); scalar.

    `constraint_reward` (r0) and `gamma` may be traced; `horizon` (T) is static.
    """
    return constraint_reward * (1.0 - gamma**horizon) / (1.0 - gamma)


def estimate_returns(
    nets: Networks, critic_params: Params, actor_params: Params, init_obs: jax.Array, key: jax.Array
) -> jax.Array:
    """J_{i,k} (Eq. 6, rho = 1): the mean over initial states s0 of min-twin Q_{i,k}(s0, a0),
    with a0 sampled from the current policies of all agents.

    init_obs: `(m, num_agents*agent_obs)` flat observations drawn from `env.reset`. The trainer
    draws these m states once per training iteration and shares them across that iteration's
    `updates_per_step` gradient updates (the critics and actors still change between updates,
    so J is re-evaluated each update on the same states).

    Returns `(num_agents, num_phases)`.
    """
    obs_agents = split_agents(init_obs, nets.num_agents)  # (num_agents, m, agent_obs)
    actions, _ = nets.sample_actions(actor_params, obs_agents, key)  # (num_agents, m, agent_action)
    q = nets.q_values(critic_params, init_obs, join_agents(actions))  # (num_agents, num_phases, 2, m)
    return jnp.mean(jnp.min(q, axis=2), axis=-1)


def select_phase(
    returns: jax.Array, thresholds: jax.Array, violated_choice: Literal["first", "most_violated"] = "first"
) -> jax.Array:
    """Eq. 7, per agent: a violated constraint if any, else the final phase.

    returns: `(num_agents, num_phases)` estimates J; thresholds: `(num_phases - 1,)` d_k.
    violated_choice: "first" picks the lowest-index violated constraint; "most_violated" the one
    with the largest shortfall d_k - J_k.
    Returns int32 `(num_agents,)` phase indices.
    """
    num_agents, num_phases = returns.shape
    final = jnp.full((num_agents,), num_phases - 1, dtype=jnp.int32)
    if num_phases == 1:
        return final
    shortfall = thresholds[None, :] - returns[:, :-1]  # (num_agents, num_phases - 1)
    violated = shortfall > 0
    if violated_choice == "first":
        chosen = jnp.argmax(violated, axis=-1)
    elif violated_choice == "most_violated":
        chosen = jnp.argmax(jnp.where(violated, shortfall, -jnp.inf), axis=-1)
    else:
        raise ValueError(f"violated_choice: {violated_choice!r}; choose 'first' or 'most_violated'")
    return jnp.where(jnp.any(violated, axis=-1), chosen.astype(jnp.int32), final)
