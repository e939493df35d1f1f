"""The losses (paper Eqs. 1-3 and 8) as plain functions of network outputs and a batch.

The trainer runs each network once per update over every row it needs (see `training.py`),
so these take what the networks produced (Q values, sampled actions and their log-probs), not
parameters; only the actor loss queries the critics itself, on joint actions it builds.

Shapes: A = num_agents, P = learner phases (1 for MSAC), B = batch size.
Every row of a batch is weighted by its `valid` flag (see `replay.py`), so discarded
transitions contribute neither values nor gradients.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from cmsac_jax.networks import Networks, Params, join_agents
from cmsac_jax.replay import Transition


def _row_weights(batch: Transition) -> jax.Array:
    """(B,) weights summing to 1 over valid rows (all zero if none is valid)."""
    return batch.valid / jnp.maximum(jnp.sum(batch.valid), 1.0)


def critic_target(
    next_q: jax.Array,
    next_log_prob: jax.Array,
    log_alpha: jax.Array,
    batch: Transition,
    rewards: jax.Array,
    gamma: jax.Array,
    entropy_weights: jax.Array | None = None,
) -> jax.Array:
    """Eq. 3 per agent and phase: y_{i,k} = r_k + gamma (1 - terminated) (min_j Q^target_{i,k,j}(s', a')
    - alpha_i log pi_i(a'_i | s'_i)), a' sampled from every agent's current policy.

    next_q: `(A, P, 2, B)` target critics at (s', a'); next_log_prob: `(A, B)` log pi_i(a'_i | s'_i).
    Truncated transitions carry terminated = 0, so they bootstrap; terminations do not.
    rewards: `(B, P)`. entropy_weights: `(P,)` scales the entropy bonus per phase (None: all
    ones, Eq. 3 as written; 0 makes that phase's critic a plain reward critic).
    Returns `(A, P, B)`, gradients stopped.
    """
    alpha = jnp.exp(log_alpha)  # (A,)
    w = jnp.ones(next_q.shape[1]) if entropy_weights is None else entropy_weights  # (P,)
    next_v = jnp.min(next_q, axis=2) - alpha[:, None, None] * w[None, :, None] * next_log_prob[:, None, :]
    target = rewards.T[None] + gamma * (1.0 - batch.terminated)[None, None] * next_v  # (A, P, B)
    return jax.lax.stop_gradient(target)


def critic_loss(q: jax.Array, target: jax.Array, batch: Transition) -> tuple[jax.Array, dict]:
    """Eq. 2 per agent and phase: the valid-weighted mean squared TD error, summed over twins.

    q: `(A, P, 2, B)` the critics at (s, a); target: `(A, P, B)` from `critic_target`.
    Returns `(A, P)` losses (each depends only on its own critics; Eq. 8's phase mask is applied
    by the trainer to this vector's gradient) and aux metrics.
    """
    sq_err = jnp.square(q - target[:, :, None, :])
    per_critic = jnp.sum(sq_err * _row_weights(batch), axis=-1)  # (A, P, 2)
    return jnp.sum(per_critic, axis=-1), {"q/mean": jnp.mean(q)}


def actor_loss(
    actions: jax.Array,
    log_prob: jax.Array,
    nets: Networks,
    critic_params: Params,
    log_alpha: jax.Array,
    batch: Transition,
    phase: jax.Array,
) -> tuple[jax.Array, dict]:
    """Eq. 1 with Q replaced by the selected phase's min-twin critic (Sec. 4.3).

    actions: `(A, B, act)` reparameterized samples of every agent's policy at its own
    observations in batch.obs, log_prob: `(A, B)` their log-probabilities (differentiate this
    loss through both). phase: int `(A,)` the phase selected for each agent.
    Agent i's loss is mean_b[alpha_i log pi_i(a_i|s_i) - min_j Q_{i,phase_i,j}(s, a)], where a
    holds agent i's sample and the OTHER agents' samples with gradients stopped (so agent i's
    actor is trained only through its own action, and the critic is queried on current-policy
    joint actions, as in the target).
    Returns the loss summed over agents and aux (with the per-agent log-probs `(A, B)`).
    """
    frozen = jax.lax.stop_gradient(actions)
    own = jnp.eye(nets.num_agents, dtype=actions.dtype)[:, :, None, None]  # (A, A, 1, 1)
    joint = join_agents(jnp.moveaxis(frozen[None] + own * (actions - frozen)[None], 1, 0))  # (A, B, A*act)

    agents = jnp.arange(nets.num_agents)
    selected = jax.tree.map(lambda x: x[agents, phase], critic_params)  # leaves (A, 2, ...)
    q = jax.vmap(nets.twin_q, in_axes=(0, None, 0))(selected, batch.obs, joint)  # (A, 2, B)
    alpha = jax.lax.stop_gradient(jnp.exp(log_alpha))  # (A,)
    per_agent = jnp.sum((alpha[:, None] * log_prob - jnp.min(q, axis=1)) * _row_weights(batch), axis=-1)  # (A,)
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
