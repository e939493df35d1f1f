"""A fixed-capacity replay buffer that lives on the device, inside the train state.

Layout: one `Transition` whose leaves carry a leading `capacity` axis. Observations and actions
are stored flat and agent-major, exactly as the env produces them:

    obs, next_obs   (capacity, num_agents * agent_obs)
    action          (capacity, num_agents * agent_action)
    phase_rewards   (capacity, num_env_phases)   team reward of every env phase
    terminated      (capacity,)   1.0: termination (no bootstrap); truncation stores 0.0
    valid           (capacity,)   0.0: the env flagged the transition `discard`

Discarded transitions are written (so that a whole env-step batch is one static-shape write) but
their contents are zeroed and `valid` is 0; the losses weight every row by `valid`, so such a
row never contributes a value or a gradient. Sampling is uniform over the rows written so far
(never an unwritten row); a sampled discarded row only shrinks that batch's effective size.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct


@struct.dataclass
class Transition:
    obs: jax.Array
    action: jax.Array
    phase_rewards: jax.Array
    next_obs: jax.Array
    terminated: jax.Array
    valid: jax.Array


@struct.dataclass
class ReplayBuffer:
    data: Transition  # every leaf (capacity, ...)
    position: jax.Array  # int32 (): the next row to write
    size: jax.Array  # int32 (): rows written so far, at most capacity

    @property
    def capacity(self) -> int:
        return self.data.valid.shape[0]


def init_buffer(capacity: int, obs_size: int, action_size: int, num_phases: int) -> ReplayBuffer:
    z = lambda *shape: jnp.zeros((capacity,) + shape, dtype=jnp.float32)
    data = Transition(
        obs=z(obs_size), action=z(action_size), phase_rewards=z(num_phases),
        next_obs=z(obs_size), terminated=z(), valid=z(),
    )
    return ReplayBuffer(data=data, position=jnp.zeros((), jnp.int32), size=jnp.zeros((), jnp.int32))


def sanitize(batch: Transition) -> Transition:
    """Zeroes every field of rows with valid == 0 (they may hold NaNs from a diverged copy)."""

    def clean(x: jax.Array) -> jax.Array:
        keep = (batch.valid > 0).reshape((-1,) + (1,) * (x.ndim - 1))
        return jnp.where(keep, x, 0.0)

    return jax.tree.map(clean, batch.replace(valid=jnp.asarray(batch.valid > 0, jnp.float32)))


def insert(buffer: ReplayBuffer, batch: Transition) -> ReplayBuffer:
    """Appends a batch of n <= capacity transitions (leaves (n, ...)) circularly."""
    batch = sanitize(batch)
    n = batch.valid.shape[0]
    if n > buffer.capacity:
        raise ValueError(f"cannot insert {n} transitions into a buffer of capacity {buffer.capacity}")
    # One scatter at rows position, position+1, ... modulo capacity. It updates the buffer in
    # place at any capacity: two dynamic_update_slices (tail, then wrapped head) copied a 2M-row
    # buffer every step on an H100 (2.1 ms of a 12.7 ms training iteration), and under a
    # sharded buffer a traced-offset slice gathers the whole buffer onto every device.
    rows_at = (buffer.position + jnp.arange(n)) % buffer.capacity
    data = jax.tree.map(
        lambda leaf, rows: leaf.at[rows_at].set(rows.astype(leaf.dtype), unique_indices=True, mode="promise_in_bounds"),
        buffer.data, batch,
    )
    return ReplayBuffer(
        data=data,
        position=(buffer.position + n) % buffer.capacity,
        size=jnp.minimum(buffer.size + n, buffer.capacity),
    )


def sample(buffer: ReplayBuffer, key: jax.Array, batch_size: int) -> Transition:
    """Uniform over the rows written so far; leaves (batch_size, ...)."""
    idx = jax.random.randint(key, (batch_size,), 0, jnp.maximum(buffer.size, 1))
    return jax.tree.map(lambda x: x[idx], buffer.data)
