"""The three losses as plain functions of params and a batch (paper Eqs. 1-3 and 8).

Shapes: A = num_agents, P = learner phases (1 for MSAC), B = batch size.
Every row of a batch is weighted by its `valid` flag (see `replay.py`), so discarded
transitions contribute neither values nor gradients.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from cmsac_jax.networks import Networks, Params, join_agents, split_agents
from cmsac_jax.replay import Transition


def _row_weights(batch: Transition) -> jax.Array:
    """(B,) weights summing to 1 over valid rows (all zero if none is valid)."""
    return batch.valid / jnp.maximum(jnp.sum(batch.valid), 1.0)


def critic_target(
    nets: Networks,
    target_critic_params: Params,
    actor_params: Params,
    log_alpha: jax.Array,
    batch: Transition,
    rewards: jax.Array,
    gamma: jax.Array,
    key: jax.Array,
    entropy_weights: jax.Array | None = None,
) -> jax.Array:
    """Eq. 3 per agent and phase: y_{i,k} = r_k + gamma (1 - terminated) (min_j Q^target_{i,k,j}(s', a')
    - alpha_i log pi_i(a'_i | s'_i)), a' sampled from every agent's current policy.

    Truncated transitions carry terminated = 0, so they bootstrap; terminations do not.
    rewards: `(B, P)`. entropy_weights: `(P,)` scales the entropy bonus per phase (None: all
    ones, Eq. 3 as written; 0 makes that phase's critic a plain reward critic).
    Returns `(A, P, B)`, gradients stopped.
    """
    next_obs_agents = split_agents(batch.next_obs, nets.num_agents)  # (A, B, agent_obs)
    next_actions, next_log_prob = nets.sample_actions(actor_params, next_obs_agents, key)  # (A, B, act), (A, B)
    next_q = nets.q_values(target_critic_params, batch.next_obs, join_agents(next_actions))  # (A, P, 2, B)
    alpha = jnp.exp(log_alpha)  # (A,)
    w = jnp.ones(next_q.shape[1]) if entropy_weights is None else entropy_weights  # (P,)
    next_v = jnp.min(next_q, axis=2) - alpha[:, None, None] * w[None, :, None] * next_log_prob[:, None, :]  # (A, P, B)
    target = rewards.T[None] + gamma * (1.0 - batch.terminated)[None, None] * next_v  # (A, P, B)
    return jax.lax.stop_gradient(target)


def critic_loss(
    critic_params: Params,
    nets: Networks,
    target_critic_params: Params,
    actor_params: Params,
    log_alpha: jax.Array,
    batch: Transition,
    rewards: jax.Array,
    phase_mask: jax.Array,
    gamma: jax.Array,
    key: jax.Array,
    entropy_weights: jax.Array | None = None,
) -> tuple[jax.Array, dict]:
    """Eq. 2/3 per agent, phase and twin; Eq. 8 through `phase_mask`.

    rewards: `(B, P)` learner rewards (the env's phase rewards, or the MSAC combination).
    phase_mask: `(A, P)` 1.0 where that agent's phase critics are trained this step ("selected":
    a one-hot of the selected phase; "all": ones); a mask keeps the shapes static.
    The targets come from `critic_target`.
    Returns the loss (summed over agents, phases and twins; each critic's gradient is its own)
    and aux metrics.
    """
    target = critic_target(nets, target_critic_params, actor_params, log_alpha, batch, rewards, gamma, key,
                           entropy_weights)
    q = nets.q_values(critic_params, batch.obs, batch.action)  # (A, P, 2, B)
    sq_err = jnp.square(q - target[:, :, None, :])
    per_critic = jnp.sum(sq_err * _row_weights(batch), axis=-1)  # (A, P, 2)
    per_phase = jnp.sum(per_critic, axis=-1) * phase_mask  # (A, P)
    num_trained = jnp.maximum(jnp.sum(phase_mask), 1.0)
    aux = {"loss/critic": jnp.sum(per_phase) / num_trained, "q/mean": jnp.mean(q)}
    return jnp.sum(per_phase), aux


def actor_loss(
    actor_params: Params,
    nets: Networks,
    critic_params: Params,
    log_alpha: jax.Array,
    batch: Transition,
    phase: jax.Array,
    key: jax.Array,
) -> tuple[jax.Array, dict]:
    """Eq. 1 with Q replaced by the selected phase's min-twin critic (Sec. 4.3).

    phase: int `(A,)` the phase selected for each agent.
    Agent i's loss is mean_b[alpha_i log pi_i(a_i|s_i) - min_j Q_{i,phase_i,j}(s, a)], where a
    holds agent i's reparameterized sample and the OTHER agents' fresh samples from their
    current policies with gradients stopped (so agent i's actor is trained only through its
    own action, and the critic is queried on current-policy joint actions, as in the target).
    Returns the loss summed over agents and aux (with the per-agent log-probs `(A, B)`).
    """
    obs_agents = split_agents(batch.obs, nets.num_agents)  # (A, B, agent_obs)
    actions, log_prob = nets.sample_actions(actor_params, obs_agents, key)  # (A, B, act), (A, B)
    frozen = jax.lax.stop_gradient(actions)
    own = jnp.eye(nets.num_agents, dtype=actions.dtype)[:, :, None, None]  # (A, A, 1, 1)
    joint = join_agents(jnp.moveaxis(frozen[None] + own * (actions - frozen)[None], 1, 0))  # (A, B, A*act)

    if nets.actor_all_phases:
        # Every phase's critics on agent i's joint action, then agent i's selected phase: the
        # same values and gradients as gathering the selected critics first (the others' get
        # exact zeros), without a gather of parameters between the critic step and this pass.
        # While every critic is finite: a non-finite weight in a phase not selected turns its
        # zero cotangents into NaN here (a critic that far gone breaks its own loss anyway).
        q_all = nets.per_agent_q_values(critic_params, batch.obs, joint)  # (A, P, 2, B)
        chosen = (jnp.arange(nets.num_phases)[None, :] == phase[:, None])[:, :, None]  # (A, P, 1)
        min_q = jnp.sum(jnp.where(chosen, jnp.min(q_all, axis=2), 0.0), axis=1)  # (A, B)
    else:  # the selected phase's critics alone
        agents = jnp.arange(nets.num_agents)
        selected = jax.tree.map(lambda x: x[agents, phase], critic_params)  # leaves (A, 2, ...)
        min_q = jnp.min(nets.per_agent_twin_q(selected, batch.obs, joint), axis=1)  # (A, B)
    alpha = jax.lax.stop_gradient(jnp.exp(log_alpha))  # (A,)
    per_agent = jnp.sum((alpha[:, None] * log_prob - min_q) * _row_weights(batch), axis=-1)  # (A,)
    return jnp.sum(per_agent), {"loss/actor": jnp.mean(per_agent), "log_prob": log_prob}


def alpha_loss(
    log_alpha: jax.Array, log_prob: jax.Array, batch: Transition, target_entropy: float
) -> tuple[jax.Array, dict]:
    """Per-agent temperature loss -alpha_i * mean_b[log pi_i + target_entropy] (SAC).

    log_prob: `(A, B)` log-probs of fresh policy samples (treated as constants).
    Returns the loss summed over agents (each log_alpha_i gets its own gradient) and aux.
    """
    gap = jax.lax.stop_gradient(jnp.sum((log_prob + target_entropy) * _row_weights(batch), axis=-1))  # (A,)
    per_agent = -jnp.exp(log_alpha) * gap
    return jnp.sum(per_agent), {"loss/alpha": jnp.mean(per_agent), "entropy": -jnp.mean(gap) + target_entropy}
