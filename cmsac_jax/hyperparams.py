"""Hyperparameters that a sweep may vary without changing any shape: traced float arrays.

They live inside the train state, so `jax.vmap` over a batch of `Hyperparams` runs a whole
sweep as one program. Nothing in the learner branches on their values in Python.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from cmsac_jax.config import AlgoConfig


@struct.dataclass
class Hyperparams:
    actor_lr: jax.Array  # ()
    critic_lr: jax.Array  # ()
    alpha_lr: jax.Array  # ()
    tau: jax.Array  # () polyak factor for the target critics
    init_alpha: jax.Array  # () entropy temperature at init
    gamma: jax.Array  # () discount
    constraint_reward: jax.Array  # () r0 in Eq. 5
    msac_weights: jax.Array  # (num_env_phases,) MSAC reward weights
    msac_bias: jax.Array  # () MSAC reward bias

    @classmethod
    def from_config(cls, algo: AlgoConfig) -> "Hyperparams":
        f = lambda x: jnp.asarray(x, dtype=jnp.float32)
        return cls(
            actor_lr=f(algo.actor_lr),
            critic_lr=f(algo.critic_lr),
            alpha_lr=f(algo.alpha_lr),
            tau=f(algo.tau),
            init_alpha=f(algo.init_alpha),
            gamma=f(algo.gamma),
            constraint_reward=f(algo.constraint_reward),
            msac_weights=f(algo.msac_weights),
            msac_bias=f(algo.msac_bias),
        )

    def replace_values(self, **values) -> "Hyperparams":
        """Like `replace`, converting Python numbers to float32 arrays."""
        return self.replace(**{k: jnp.asarray(v, dtype=jnp.float32) for k, v in values.items()})
