"""A tiny two-agent, two-phase task that obeys the env contract, for tests and examples.

Each agent outputs one number a_i in [-1, 1]. Write u = (a_0 + a_1) / 2 ("lift") and
v = (a_0 - a_1) / 2 ("tilt"). The phase rewards (both in [0, 1], shared by the team) are

    phase 0 (constraint): r_lift = exp(-4 (u - lift_target)^2)
    phase 1 (objective):  r_tilt = (1 + v) / 2

The objective alone is maximized by a = (1, -1) (v = 1, u = 0), where r_lift = exp(-4 *
lift_target^2) (0.077 at the default 0.8): the unconstrained optimum violates the
constraint. With a per-step constraint level r0, r_lift >= r0 needs |u - lift_target| <=
sqrt(ln(1/r0) / 4); with a_0 <= 1 the constrained optimum is a_0 = 1, a_1 = 2 u_min - 1,
u_min = lift_target - sqrt(ln(1/r0) / 4). At r0 = 0.9: u_min = 0.638, v = 0.362,
r_tilt = 0.681. A policy near zero (a fresh one) gets r_lift ~ 0.08: it starts violating.

Each agent observes [t / T, its own previous action, the other's previous action].
Episodes truncate at T and never terminate, except that `terminate_below` (if set) ends an
episode when u drops below it (a stand-in for dropping the load).
"""

from __future__ import annotations

from typing import Optional

import jax
import jax.numpy as jnp
from brax.envs.base import Env, State


class ToyLiftTilt(Env):
    num_agents = 2
    agent_obs_size = 3
    agent_action_size = 1
    num_phases = 2

    def __init__(self, episode_length: int = 16, lift_target: float = 0.8, terminate_below: Optional[float] = None):
        self.episode_length = episode_length
        self.lift_target = lift_target
        self.terminate_below = terminate_below

    @property
    def observation_size(self) -> int:
        return self.num_agents * self.agent_obs_size

    @property
    def action_size(self) -> int:
        return self.num_agents * self.agent_action_size

    @property
    def backend(self) -> str:
        return "jax"

    def _obs(self, steps: jax.Array, prev_action: jax.Array) -> jax.Array:
        t = jnp.broadcast_to(steps / self.episode_length, (self.num_agents, 1))
        own_other = jnp.stack([prev_action, prev_action[::-1]], axis=-1)  # (num_agents, 2)
        return jnp.concatenate([t, own_other], axis=-1).reshape(-1)  # (num_agents * agent_obs,)

    def reset(self, rng: jax.Array) -> State:
        prev_action = jax.random.uniform(rng, (self.num_agents,), minval=-1.0, maxval=1.0)
        zero = jnp.zeros(())
        return State(
            pipeline_state=None,
            obs=self._obs(zero, prev_action),
            reward=zero,
            done=zero,
            metrics={"lift": zero, "tilt": zero},
            info={
                "phase_rewards": jnp.zeros((self.num_phases,)),
                "steps": zero,
                "truncation": zero,
                "discard": zero,
                "prev_action": prev_action,
            },
        )

    def step(self, state: State, action: jax.Array) -> State:
        a = jnp.clip(action.reshape(self.num_agents), -1.0, 1.0)
        lift, tilt = jnp.mean(a), (a[0] - a[1]) / 2.0
        r_lift = jnp.exp(-4.0 * jnp.square(lift - self.lift_target))
        r_tilt = (1.0 + tilt) / 2.0
        steps = state.info["steps"] + 1.0
        terminated = jnp.zeros(()) if self.terminate_below is None else (lift < self.terminate_below).astype(jnp.float32)
        truncated = (steps >= self.episode_length).astype(jnp.float32) * (1.0 - terminated)
        return state.replace(
            obs=self._obs(steps, a),
            reward=r_lift + r_tilt,
            done=jnp.maximum(terminated, truncated),
            metrics={"lift": lift, "tilt": tilt},
            info={
                **state.info,
                "phase_rewards": jnp.stack([r_lift, r_tilt]),
                "steps": steps,
                "truncation": truncated,
                "prev_action": a,
            },
        )
