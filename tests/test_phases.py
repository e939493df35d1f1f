"""Eq. 5-7: constraint thresholds, return estimates and phase selection."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cmsac_jax.networks import Networks
from cmsac_jax.phases import constraint_threshold, estimate_returns, select_phase


def test_violated_constraint_selects_its_phase():
    returns = jnp.array([[5.0, 0.0], [20.0, 0.0]])  # agent 0 violates d = 10, agent 1 does not
    np.testing.assert_array_equal(select_phase(returns, jnp.array([10.0])), [0, 1])


def test_no_violation_selects_final_phase():
    returns = jnp.array([[10.5, 10.0, -3.0], [11.0, 12.0, 100.0]])  # J == d is satisfied
    np.testing.assert_array_equal(select_phase(returns, jnp.array([10.0, 10.0])), [2, 2])


def test_first_violated_choice_picks_lowest_index():
    returns = jnp.array([[20.0, 9.0, 1.0, 0.0], [8.0, 2.0, 9.5, 0.0]])
    d = jnp.array([10.0, 10.0, 10.0])
    np.testing.assert_array_equal(select_phase(returns, d, "first"), [1, 0])


def test_most_violated_choice_picks_largest_shortfall():
    returns = jnp.array([[20.0, 9.0, 1.0, 0.0], [8.0, 2.0, 9.5, 0.0]])
    d = jnp.array([10.0, 10.0, 10.0])
    np.testing.assert_array_equal(select_phase(returns, d, "most_violated"), [2, 1])


def test_three_phases_with_per_phase_thresholds():
    d = jnp.array([5.0, 50.0])
    returns = jnp.array([[6.0, 40.0, 0.0], [4.0, 60.0, 0.0], [6.0, 60.0, 0.0]])
    np.testing.assert_array_equal(select_phase(returns, d), [1, 0, 2])


def test_single_phase_always_selects_it():
    np.testing.assert_array_equal(select_phase(jnp.array([[-1e9], [3.0]]), jnp.zeros((0,))), [0, 0])


def test_select_phase_jits_and_vmaps():
    returns = jnp.array([[[5.0, 0.0]], [[20.0, 0.0]]])
    out = jax.jit(jax.vmap(lambda j: select_phase(j, jnp.array([10.0]))))(returns)
    np.testing.assert_array_equal(out, [[0], [1]])


@pytest.mark.parametrize("r0,gamma,horizon", [(0.9, 0.99, 500), (0.5, 0.9, 10), (1.0, 0.8, 1)])
def test_threshold_matches_the_sum(r0, gamma, horizon):
    expected = sum(gamma**t * r0 for t in range(horizon))
    np.testing.assert_allclose(constraint_threshold(jnp.float32(r0), jnp.float32(gamma), horizon), expected, rtol=1e-5)


def test_threshold_closed_form_at_paper_values():
    # 0.9 (1 - 0.99^500) / 0.01
    np.testing.assert_allclose(constraint_threshold(0.9, 0.99, 500), 90.0 * (1 - 0.99**500), rtol=1e-6)


def _constant_critic(nets: Networks, values: np.ndarray, key):
    """Critic params whose Q_{a,p,j} is the constant values[a, p, j] (all kernels zero)."""
    params = nets.init_critic(key)
    params = jax.tree.map(jnp.zeros_like, params)
    last = f"Dense_{len(nets.hidden_sizes)}"
    params["params"][last]["bias"] = jnp.asarray(values, jnp.float32)[..., None]
    return params


def test_estimate_returns_on_known_critic():
    nets = Networks(num_agents=2, num_phases=3, agent_obs_size=3, agent_action_size=2, hidden_sizes=(8,))
    values = np.arange(12, dtype=np.float32).reshape(2, 3, 2) * np.array([1.0, -1.0])  # twin 1 negative
    critic = _constant_critic(nets, values, jax.random.PRNGKey(0))
    actor = nets.init_actor(jax.random.PRNGKey(1))
    init_obs = jax.random.normal(jax.random.PRNGKey(2), (7, 6))
    returns = estimate_returns(nets, critic, actor, init_obs, jax.random.PRNGKey(3))
    assert returns.shape == (2, 3)
    np.testing.assert_allclose(returns, values.min(axis=-1), rtol=1e-6)


def test_estimate_returns_averages_over_initial_states():
    nets = Networks(num_agents=2, num_phases=2, agent_obs_size=1, agent_action_size=1, hidden_sizes=(4,))
    critic = nets.init_critic(jax.random.PRNGKey(0))
    # Q = relu(obs_0 of agent 0) through a single hidden unit, for every agent/phase/twin.
    critic = jax.tree.map(jnp.zeros_like, critic)
    k0 = critic["params"]["Dense_0"]["kernel"].at[..., 0, 0].set(1.0)
    k1 = critic["params"]["Dense_1"]["kernel"].at[..., 0, 0].set(1.0)
    critic["params"]["Dense_0"]["kernel"], critic["params"]["Dense_1"]["kernel"] = k0, k1
    actor = nets.init_actor(jax.random.PRNGKey(1))
    init_obs = jnp.array([[1.0, 0.0], [3.0, 5.0], [-2.0, 1.0]])
    returns = estimate_returns(nets, critic, actor, init_obs, jax.random.PRNGKey(3))
    np.testing.assert_allclose(returns, np.full((2, 2), (1.0 + 3.0 + 0.0) / 3), rtol=1e-6)
