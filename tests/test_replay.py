"""The device replay buffer: circular writes, uniform sampling of written rows, discards."""

import jax
import jax.numpy as jnp
import numpy as np

from cmsac_jax.replay import Transition, init_buffer, insert, sample


def _batch(ids, valid=None):
    ids = jnp.asarray(ids, jnp.float32)
    n = ids.shape[0]
    return Transition(
        obs=jnp.stack([ids, -ids], axis=1),
        action=ids[:, None],
        phase_rewards=jnp.stack([ids, ids, ids], axis=1),
        next_obs=jnp.stack([ids + 0.5, ids], axis=1),
        terminated=jnp.zeros((n,)),
        valid=jnp.ones((n,)) if valid is None else jnp.asarray(valid, jnp.float32),
    )


insert_jit = jax.jit(insert)


def test_insert_wraps_around():
    buffer = init_buffer(capacity=10, obs_size=2, action_size=1, num_phases=3)
    for start in (1, 5, 9):  # rows ids 1..4, 5..8, 9..12
        buffer = insert_jit(buffer, _batch(np.arange(start, start + 4)))
    np.testing.assert_array_equal(buffer.data.action[:, 0], [11, 12, 3, 4, 5, 6, 7, 8, 9, 10])
    np.testing.assert_array_equal(buffer.data.obs[:, 1], -buffer.data.action[:, 0])
    np.testing.assert_array_equal(buffer.data.next_obs[:, 0], buffer.data.action[:, 0] + 0.5)
    assert int(buffer.position) == 2 and int(buffer.size) == 10


def test_insert_exactly_to_the_end_and_full_capacity_batch():
    buffer = init_buffer(capacity=6, obs_size=2, action_size=1, num_phases=3)
    buffer = insert_jit(buffer, _batch([1, 2, 3]))
    buffer = insert_jit(buffer, _batch([4, 5, 6]))
    assert int(buffer.position) == 0
    buffer = insert_jit(buffer, _batch([7, 8]))
    buffer = jax.jit(insert)(buffer, _batch([9, 10, 11, 12, 13, 14]))  # n == capacity, from position 2
    np.testing.assert_array_equal(buffer.data.action[:, 0], [13, 14, 9, 10, 11, 12])
    assert int(buffer.position) == 2 and int(buffer.size) == 6


def test_sampling_never_returns_unwritten_rows_and_is_uniform():
    buffer = init_buffer(capacity=100, obs_size=2, action_size=1, num_phases=3)
    buffer = insert_jit(buffer, _batch(np.arange(1, 6)))
    batch = jax.jit(sample, static_argnums=2)(buffer, jax.random.PRNGKey(0), 20_000)
    ids = np.asarray(batch.action[:, 0])
    assert set(np.unique(ids)) == {1.0, 2.0, 3.0, 4.0, 5.0}
    counts = np.bincount(ids.astype(int))[1:]
    np.testing.assert_allclose(counts / ids.size, 0.2, atol=0.02)


def test_discarded_rows_are_zeroed_and_flagged():
    buffer = init_buffer(capacity=8, obs_size=2, action_size=1, num_phases=3)
    batch = _batch([1, 2, 3, 4], valid=[1, 0, 1, 0])
    batch = batch.replace(obs=batch.obs.at[1].set(jnp.nan), phase_rewards=batch.phase_rewards.at[3].set(jnp.inf))
    buffer = insert_jit(buffer, batch)
    np.testing.assert_array_equal(buffer.data.valid[:4], [1, 0, 1, 0])
    assert np.all(np.isfinite(buffer.data.obs)) and np.all(np.isfinite(buffer.data.phase_rewards))
    np.testing.assert_array_equal(buffer.data.action[:4, 0], [1, 0, 3, 0])
