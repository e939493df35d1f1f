"""Per-agent tanh-Gaussian actors and per-agent, per-phase twin centralized critics.

Agents, phases and twins are stacked leading axes of ONE parameter pytree (built by vmapping
`init` over keys), never Python loops over copies:

- actor params: every leaf `(num_agents, ...)`; actor i sees only its own observation.
- critic params: every leaf `(num_agents, num_phases, 2, ...)`; each critic sees the flat
  observation of all agents and the flat action of all agents (centralized training).

Observations and actions cross this module in two layouts:
- flat, agent-major, as the env returns them: `(..., num_agents * size)`;
- per agent, agent axis first: `(num_agents, ..., size)` (what vmapped actors consume).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Any, Sequence

import flax.linen as nn
import jax
import jax.numpy as jnp

from cmsac_jax import fused_mlp

Params = Any

LOG_STD_MIN = -5.0
LOG_STD_MAX = 2.0


class MLP(nn.Module):
    """len(hidden_sizes) relu layers and a linear output layer."""

    hidden_sizes: Sequence[int]
    out_size: int

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        for size in self.hidden_sizes:
            x = nn.relu(nn.Dense(size)(x))
        return nn.Dense(self.out_size)(x)


def split_agents(flat: jax.Array, num_agents: int) -> jax.Array:
    """`(..., num_agents * d)` agent-major -> `(num_agents, ..., d)`."""
    per_agent = flat.reshape(flat.shape[:-1] + (num_agents, flat.shape[-1] // num_agents))
    return jnp.moveaxis(per_agent, -2, 0)


def join_agents(per_agent: jax.Array) -> jax.Array:
    """`(num_agents, ..., d)` -> `(..., num_agents * d)` agent-major."""
    moved = jnp.moveaxis(per_agent, 0, -2)
    return moved.reshape(moved.shape[:-2] + (moved.shape[-2] * moved.shape[-1],))


def tanh_gaussian_log_prob(pre_tanh: jax.Array, mean: jax.Array, log_std: jax.Array) -> jax.Array:
    """log pi(tanh(u)) for u ~ N(mean, exp(log_std)), summed over the last (action) axis."""
    normal = -0.5 * jnp.square((pre_tanh - mean) / jnp.exp(log_std)) - log_std - 0.5 * jnp.log(2.0 * jnp.pi)
    # log(1 - tanh(u)^2), written so that it stays finite for large |u|.
    log_det = 2.0 * (jnp.log(2.0) - pre_tanh - jax.nn.softplus(-2.0 * pre_tanh))
    return jnp.sum(normal - log_det, axis=-1)


@dataclass(frozen=True)
class Networks:
    """Static description of the networks; methods are pure functions of params and inputs."""

    num_agents: int
    num_phases: int
    agent_obs_size: int
    agent_action_size: int
    hidden_sizes: tuple[int, ...]
    # "xla": flax layers that XLA compiles; "pallas": each stacked pass as one Pallas kernel
    # (`fused_mlp`, for the GPU; the same numbers up to float rounding)
    kernel: str = "xla"
    # "shared": critics that see one input read one copy; "per_critic" and "per_critic_selected":
    # each its own copy (`_stacked_q`; the two differ in the actor loss's critic pass,
    # `losses.actor_loss`; config key algo.critic_inputs)
    critic_inputs: str = "per_critic_selected"

    def __post_init__(self):  # a list of sizes works too: the jitted inits hash this description
        object.__setattr__(self, "hidden_sizes", tuple(int(h) for h in self.hidden_sizes))

    @property
    def actor(self) -> MLP:
        return MLP(self.hidden_sizes, 2 * self.agent_action_size)

    @property
    def critic(self) -> MLP:
        return MLP(self.hidden_sizes, 1)

    # the two things `critic_inputs` picks
    @property
    def own_inputs(self) -> bool:
        """Every critic reads its own copy of its input ("per_critic", "per_critic_selected")."""
        return self.critic_inputs != "shared"

    @property
    def actor_all_phases(self) -> bool:
        """The actor step runs every phase's critics and keeps the selected phase's ("per_critic"),
        rather than gathering the selected phase's critics first."""
        return self.critic_inputs == "per_critic"

    # Jitted (self is static: a frozen dataclass), so an init outside a compiled program is one
    # program per network shape, not one per random op and layer shape.
    @partial(jax.jit, static_argnums=0)
    def init_actor(self, key: jax.Array) -> Params:
        keys = jax.random.split(key, self.num_agents)
        dummy = jnp.zeros((self.agent_obs_size,))
        return jax.vmap(lambda k: self.actor.init(k, dummy))(keys)

    @partial(jax.jit, static_argnums=0)
    def init_critic(self, key: jax.Array) -> Params:
        keys = jax.random.split(key, self.num_agents * self.num_phases * 2)
        keys = keys.reshape(self.num_agents, self.num_phases, 2, -1)
        dummy = jnp.zeros((self.num_agents * (self.agent_obs_size + self.agent_action_size),))
        init = lambda k: self.critic.init(k, dummy)
        return jax.vmap(jax.vmap(jax.vmap(init)))(keys)

    def actor_dist(self, actor_params: Params, obs: jax.Array) -> tuple[jax.Array, jax.Array]:
        """obs `(num_agents, ..., agent_obs)` -> mean, log_std `(num_agents, ..., agent_action)`."""
        if self.kernel == "pallas":
            rows = obs.reshape(obs.shape[0], -1, obs.shape[-1])
            out = fused_mlp.stacked_mlp(fused_mlp.dense_layers(actor_params, 1), rows)
            out = out.reshape(obs.shape[:-1] + out.shape[-1:])
        else:
            out = jax.vmap(self.actor.apply)(actor_params, obs)
        mean, raw_log_std = jnp.split(out, 2, axis=-1)
        # A smooth squash keeps gradients alive at the bounds (a hard clip would zero them).
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (jnp.tanh(raw_log_std) + 1.0)
        return mean, log_std

    def sample_actions(self, actor_params: Params, obs: jax.Array, key: jax.Array) -> tuple[jax.Array, jax.Array]:
        """Reparameterized samples: actions `(num_agents, ..., agent_action)` in (-1, 1) and
        their log-probabilities `(num_agents, ...)`."""
        mean, log_std = self.actor_dist(actor_params, obs)
        pre_tanh = mean + jnp.exp(log_std) * jax.random.normal(key, mean.shape)
        return jnp.tanh(pre_tanh), tanh_gaussian_log_prob(pre_tanh, mean, log_std)

    def deterministic_actions(self, actor_params: Params, obs: jax.Array) -> jax.Array:
        """tanh of the mean, `(num_agents, ..., agent_action)`."""
        mean, _ = self.actor_dist(actor_params, obs)
        return jnp.tanh(mean)

    def _stacked_q(self, critic_params: Params, stack_ndim: int, inputs: jax.Array, shared_ndim: int) -> jax.Array:
        """Critics stacked over the first `stack_ndim` axes of their params on `inputs`
        `(stack[:stack_ndim - shared_ndim]..., ..., joint)`: the critics of the last `shared_ndim`
        stack axes see the same input -> `(stack..., ...)`.

        With `critic_inputs` "per_critic" (or "per_critic_selected") the input is broadcast to
        every critic even where they share it: each layer is then one batched product whose bias
        and relu XLA fuses into it, and the first layer's weight gradient comes out in the
        parameters' layout. A shared input makes XLA write the first layer as one product over
        all those critics' columns, then transpose its output for the bias and relu, and the
        weight gradient back (three more kernels in a row in every update,
        `benchmarks/program_size.py --gpu-target`)."""
        stack = jax.tree.leaves(critic_params)[0].shape[:stack_ndim]
        if self.own_inputs:
            own = inputs.reshape(inputs.shape[: stack_ndim - shared_ndim] + (1,) * shared_ndim + inputs.shape[stack_ndim - shared_ndim:])
            inputs, shared_ndim = jnp.broadcast_to(own, stack + own.shape[stack_ndim:]), 0
        one = lambda params, x: self.critic.apply(params, x)[..., 0]
        for _ in range(shared_ndim):
            one = jax.vmap(one, in_axes=(0, None))
        for _ in range(stack_ndim - shared_ndim):
            one = jax.vmap(one)
        return one(critic_params, inputs)

    def _fused_q(self, critic_params: Params, stack_ndim: int, inputs: jax.Array, groups: int) -> jax.Array:
        """Critics stacked over the first `stack_ndim` axes of their params, on `inputs`
        `(groups, ..., joint)` -> `(stack..., ...)`."""
        rows = inputs.reshape(groups, -1, inputs.shape[-1])
        q = fused_mlp.stacked_mlp(fused_mlp.dense_layers(critic_params, stack_ndim), rows)[..., 0]
        stack = jax.tree.leaves(critic_params)[0].shape[:stack_ndim]
        return q.reshape(stack + inputs.shape[1:-1])

    def _per_agent_q(self, params: Params, stack_ndim: int, obs: jax.Array, action: jax.Array) -> jax.Array:
        """Agent i's critics (leaves `(num_agents, stack..., ...)`, `stack_ndim` axes in all) on
        its own joint action `(num_agents, ..., A*agent_action)`, flat obs shared ->
        `(num_agents, stack..., ...)`."""
        obs = jnp.broadcast_to(obs, action.shape[:-1] + obs.shape[-1:])
        joint = jnp.concatenate([obs, action], axis=-1)  # (num_agents, ..., joint)
        if self.kernel == "pallas":
            return self._fused_q(params, stack_ndim, joint, self.num_agents)
        return self._stacked_q(params, stack_ndim, joint, stack_ndim - 1)

    def per_agent_twin_q(self, twin_params: Params, obs: jax.Array, action: jax.Array) -> jax.Array:
        """Agent i's twin critics (leaves `(num_agents, 2, ...)`) on its own joint action
        `(num_agents, ..., A*agent_action)`, flat obs shared -> `(num_agents, 2, ...)`."""
        return self._per_agent_q(twin_params, 2, obs, action)

    def per_agent_q_values(self, critic_params: Params, obs: jax.Array, action: jax.Array) -> jax.Array:
        """Agent i's critics of every phase and twin (leaves `(num_agents, num_phases, 2, ...)`)
        on its own joint action `(num_agents, ..., A*agent_action)` -> `(num_agents, num_phases, 2, ...)`."""
        return self._per_agent_q(critic_params, 3, obs, action)

    def q_values(self, critic_params: Params, obs: jax.Array, action: jax.Array) -> jax.Array:
        """Every agent's, phase's and twin's critic on the same joint input ->
        `(num_agents, num_phases, 2, ...)`."""
        if self.kernel == "pallas":
            return self._fused_q(critic_params, 3, jnp.concatenate([obs, action], axis=-1)[None], 1)
        return self._stacked_q(critic_params, 3, jnp.concatenate([obs, action], axis=-1), 3)
