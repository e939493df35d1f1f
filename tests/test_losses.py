"""Losses (Eqs. 1-3, 8, temperature) against hand computations on constant / tiny networks."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cmsac_jax import losses
from cmsac_jax.networks import LOG_STD_MAX, LOG_STD_MIN, Networks
from cmsac_jax.replay import Transition

A, P, O, ACT, B = 2, 2, 3, 1, 5
NETS = Networks(num_agents=A, num_phases=P, agent_obs_size=O, agent_action_size=ACT, hidden_sizes=(4,))
LAST = "Dense_1"


def constant_actor(mean, raw_log_std):
    """Actor params with zero kernels: every agent's mean and raw log-std are constants (A, ACT)."""
    params = jax.tree.map(jnp.zeros_like, NETS.init_actor(jax.random.PRNGKey(0)))
    params["params"][LAST]["bias"] = jnp.concatenate([jnp.asarray(mean), jnp.asarray(raw_log_std)], axis=-1)
    return params


def constant_critic(values):
    """Critic params with Q_{a,p,j} = values[a, p, j]."""
    params = jax.tree.map(jnp.zeros_like, NETS.init_critic(jax.random.PRNGKey(1)))
    params["params"][LAST]["bias"] = jnp.asarray(values, jnp.float32)[..., None]
    return params


def np_log_prob(pre, mean, log_std):
    """Reference tanh-Gaussian log-density (summed over the action axis), in float64 numpy."""
    pre, mean, log_std = (np.asarray(x, np.float64) for x in (pre, mean, log_std))
    gauss = -0.5 * ((pre - mean) / np.exp(log_std)) ** 2 - log_std - 0.5 * np.log(2 * np.pi)
    return np.sum(gauss - np.log(1 - np.tanh(pre) ** 2), axis=-1)


def squash(raw):
    return LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (np.tanh(raw) + 1)


MEAN = np.array([[0.3], [-0.2]], np.float32)
RAW = np.array([[-0.5], [0.1]], np.float32)
LOG_ALPHA = jnp.log(jnp.array([0.2, 0.05]))


@pytest.fixture(scope="module")
def batch():
    k = jax.random.split(jax.random.PRNGKey(7), 4)
    return Transition(
        obs=jax.random.normal(k[0], (B, A * O)),
        action=jax.random.uniform(k[1], (B, A * ACT), minval=-1, maxval=1),
        phase_rewards=jax.random.uniform(k[2], (B, P)),
        next_obs=jax.random.normal(k[3], (B, A * O)),
        terminated=jnp.array([0.0, 1.0, 0.0, 0.0, 1.0]),
        valid=jnp.array([1.0, 1.0, 1.0, 0.0, 1.0]),
    )


def reference_log_prob(key):
    eps = np.asarray(jax.random.normal(key, (A, B, ACT)))
    log_std = squash(RAW)[:, None, :]
    pre = MEAN[:, None, :] + np.exp(log_std) * eps
    return np_log_prob(pre, MEAN[:, None, :], log_std)  # (A, B)


def test_critic_loss_matches_hand_computation(batch):
    q_vals = np.array([[[1.0, 2.0], [0.5, -1.0]], [[3.0, 3.5], [0.0, 0.2]]])
    target_vals = np.array([[[2.0, 1.5], [0.3, 0.4]], [[-1.0, 0.0], [5.0, 4.0]]])
    mask = jnp.array([[1.0, 0.0], [1.0, 1.0]])
    gamma, key = 0.9, jax.random.PRNGKey(3)
    loss, _ = losses.critic_loss(
        constant_critic(q_vals), NETS, constant_critic(target_vals), constant_actor(MEAN, RAW), LOG_ALPHA,
        batch, batch.phase_rewards, mask, jnp.float32(gamma), key,
    )
    logp = reference_log_prob(key)
    alpha = np.exp(np.asarray(LOG_ALPHA))
    r, term, valid = (np.asarray(x, np.float64) for x in (batch.phase_rewards, batch.terminated, batch.valid))
    expected = 0.0
    for a in range(A):
        for p in range(P):
            y = r[:, p] + gamma * (1 - term) * (target_vals[a, p].min() - alpha[a] * logp[a])
            for j in range(2):
                expected += mask[a, p] * np.sum(valid * (q_vals[a, p, j] - y) ** 2) / valid.sum()
    np.testing.assert_allclose(loss, expected, rtol=1e-5)


def test_truncation_bootstraps_and_termination_does_not(batch):
    target_vals = np.full((A, P, 2), 10.0)
    gamma, key = 0.9, jax.random.PRNGKey(4)
    # Same transitions, once marked terminated and once merely truncated (terminated = 0).
    terminated = batch.replace(terminated=jnp.ones((B,)))
    truncated = batch.replace(terminated=jnp.zeros((B,)))
    args = (NETS, constant_critic(target_vals), constant_actor(MEAN, RAW), LOG_ALPHA)
    y_term = losses.critic_target(*args, terminated, batch.phase_rewards, jnp.float32(gamma), key)
    y_trunc = losses.critic_target(*args, truncated, batch.phase_rewards, jnp.float32(gamma), key)
    r = np.asarray(batch.phase_rewards).T[None]  # (1, P, B)
    np.testing.assert_allclose(y_term, np.broadcast_to(r, (A, P, B)), rtol=1e-6)
    logp = reference_log_prob(key)
    alpha = np.exp(np.asarray(LOG_ALPHA))
    expected = r + gamma * (10.0 - alpha[:, None, None] * logp[:, None, :])
    np.testing.assert_allclose(y_trunc, expected, rtol=1e-5)


def test_critic_mask_trains_only_selected_phase(batch):
    critic = NETS.init_critic(jax.random.PRNGKey(5))
    mask = jnp.array([[0.0, 1.0], [1.0, 0.0]])
    grads, _ = jax.grad(losses.critic_loss, has_aux=True)(
        critic, NETS, critic, constant_actor(MEAN, RAW), LOG_ALPHA, batch, batch.phase_rewards, mask,
        jnp.float32(0.9), jax.random.PRNGKey(0),
    )
    norms = sum(jnp.sum(jnp.square(g), axis=tuple(range(2, g.ndim))) for g in jax.tree.leaves(grads))  # (A, P)
    assert np.all(np.asarray(norms)[np.asarray(mask) == 0] == 0)
    assert np.all(np.asarray(norms)[np.asarray(mask) == 1] > 0)


def test_actor_loss_uses_selected_phase_min_twin(batch):
    q_vals = np.array([[[1.0, 2.0], [7.0, 5.0]], [[3.0, 3.5], [0.0, 0.2]]])
    phase = jnp.array([1, 0])
    key = jax.random.PRNGKey(6)
    loss, _ = losses.actor_loss(constant_actor(MEAN, RAW), NETS, constant_critic(q_vals), LOG_ALPHA, batch, phase, key)
    logp = reference_log_prob(key)
    alpha, valid = np.exp(np.asarray(LOG_ALPHA)), np.asarray(batch.valid)
    expected = sum(
        np.sum(valid * (alpha[a] * logp[a] - q_vals[a, int(phase[a])].min())) / valid.sum() for a in range(A)
    )
    np.testing.assert_allclose(loss, expected, rtol=1e-5)


@pytest.mark.parametrize("critic_inputs", ["shared", "per_critic", "per_critic_selected"])
def test_actor_loss_ignores_the_critics_of_phases_not_selected(batch, critic_inputs):
    nets = dataclasses.replace(NETS, critic_inputs=critic_inputs)
    actor, critic = NETS.init_actor(jax.random.PRNGKey(3)), NETS.init_critic(jax.random.PRNGKey(4))
    phase = jnp.array([1, 0])
    # every critic of the phase each agent did NOT select, replaced by other (large) weights
    other = (jnp.arange(P)[None, :] != phase[:, None])  # (A, P)
    noise = jax.tree.map(lambda x: 100.0 * jax.random.normal(jax.random.PRNGKey(5), x.shape), critic)
    swapped = jax.tree.map(lambda x, n: jnp.where(other.reshape(other.shape + (1,) * (x.ndim - 2)), n, x), critic, noise)
    loss_grad = jax.value_and_grad(losses.actor_loss, has_aux=True)
    (l1, _), g1 = loss_grad(actor, nets, critic, LOG_ALPHA, batch, phase, jax.random.PRNGKey(0))
    (l2, _), g2 = loss_grad(actor, nets, swapped, LOG_ALPHA, batch, phase, jax.random.PRNGKey(0))
    np.testing.assert_allclose(l2, l1, rtol=1e-6)
    for a, b in zip(jax.tree.leaves(g1), jax.tree.leaves(g2)):
        np.testing.assert_allclose(b, a, rtol=1e-5, atol=1e-7)
    # ... while the selected phase's critics do move it
    (l3, _), _ = loss_grad(actor, nets, jax.tree.map(lambda x, n: jnp.where(
        other.reshape(other.shape + (1,) * (x.ndim - 2)), x, n), critic, noise), LOG_ALPHA, batch, phase, jax.random.PRNGKey(0))
    assert abs(float(l3) - float(l1)) > 1e-3


@pytest.mark.parametrize("agents, phases", [(3, 3), (2, 1)])  # generic in both; one phase is MSAC's
def test_every_critic_input_form_gives_the_same_losses_and_gradients(agents, phases):
    kw = dict(num_agents=agents, num_phases=phases, agent_obs_size=O, agent_action_size=2, hidden_sizes=(8, 4))
    shared, per_critic, selected = (Networks(**kw, critic_inputs=form)
                                    for form in ("shared", "per_critic", "per_critic_selected"))
    actor, critic = shared.init_actor(jax.random.PRNGKey(3)), shared.init_critic(jax.random.PRNGKey(4))
    k = jax.random.split(jax.random.PRNGKey(7), 5)
    batch = Transition(
        obs=jax.random.normal(k[0], (B, agents * O)),
        action=jax.random.uniform(k[1], (B, agents * 2), minval=-1, maxval=1),
        phase_rewards=jax.random.uniform(k[2], (B, phases)),
        next_obs=jax.random.normal(k[3], (B, agents * O)),
        terminated=jnp.array([0.0, 1.0, 0.0, 0.0, 1.0]),
        valid=jnp.array([1.0, 1.0, 1.0, 0.0, 1.0]),
    )
    log_alpha = jnp.log(jnp.linspace(0.05, 0.2, agents))
    phase = jax.random.randint(k[4], (agents,), 0, phases)
    mask, key = jnp.ones((agents, phases)), jax.random.PRNGKey(8)
    for loss, args in [
        (losses.actor_loss, lambda nets: (actor, nets, critic, log_alpha, batch, phase, key)),
        (losses.critic_loss, lambda nets: (critic, nets, critic, actor, log_alpha, batch, batch.phase_rewards, mask,
                                           jnp.float32(0.99), key)),
    ]:
        loss_grad = jax.jit(jax.value_and_grad(loss, has_aux=True), static_argnums=1)  # arg 1: the networks
        (l1, _), g1 = loss_grad(*args(shared))
        for form in (per_critic, selected):
            (l2, _), g2 = loss_grad(*args(form))
            np.testing.assert_allclose(l2, l1, rtol=1e-5, err_msg=form.critic_inputs)
            for a, b in zip(jax.tree.leaves(g1), jax.tree.leaves(g2)):
                np.testing.assert_allclose(b, a, rtol=1e-4, atol=1e-6, err_msg=form.critic_inputs)


def _critic_reading_action_of(agent_of):
    """Every critic of agent i is Q = relu(action of agent agent_of[i] + 2) (one hidden unit)."""
    params = jax.tree.map(jnp.zeros_like, NETS.init_critic(jax.random.PRNGKey(2)))
    k0, b0 = params["params"]["Dense_0"]["kernel"], params["params"]["Dense_0"]["bias"]
    for i, j in enumerate(agent_of):
        k0 = k0.at[i, :, :, A * O + j * ACT, 0].set(1.0)
    params["params"]["Dense_0"]["kernel"] = k0
    params["params"]["Dense_0"]["bias"] = b0.at[..., 0].set(2.0)
    params["params"][LAST]["kernel"] = params["params"][LAST]["kernel"].at[..., 0, 0].set(1.0)
    return params


def test_actor_is_trained_only_through_its_own_action(batch):
    actor = NETS.init_actor(jax.random.PRNGKey(9))
    no_entropy = jnp.full((A,), -50.0)
    phase = jnp.array([1, 1])

    def grad_norms(critic):
        g, _ = jax.grad(losses.actor_loss, has_aux=True)(actor, NETS, critic, no_entropy, batch, phase, jax.random.PRNGKey(0))
        return np.asarray(sum(jnp.sum(jnp.square(x), axis=tuple(range(1, x.ndim))) for x in jax.tree.leaves(g)))

    # Agent i's critic reads only the OTHER agent's action: no actor gets a gradient.
    np.testing.assert_array_equal(grad_norms(_critic_reading_action_of([1, 0])), [0.0, 0.0])
    # Agent i's critic reads its own action: both actors get one.
    assert np.all(grad_norms(_critic_reading_action_of([0, 1])) > 0)


def test_alpha_loss_matches_hand_computation(batch):
    log_prob = jax.random.normal(jax.random.PRNGKey(1), (A, B))
    target_entropy = -1.0
    loss, _ = losses.alpha_loss(LOG_ALPHA, log_prob, batch, target_entropy)
    valid = np.asarray(batch.valid)
    expected = sum(
        -np.exp(float(LOG_ALPHA[a])) * np.sum(valid * (np.asarray(log_prob[a]) + target_entropy)) / valid.sum()
        for a in range(A)
    )
    np.testing.assert_allclose(loss, expected, rtol=1e-5)
    grad = jax.grad(lambda la: losses.alpha_loss(la, log_prob, batch, target_entropy)[0])(LOG_ALPHA)
    # Entropy below target (log_prob + target_entropy > 0) raises alpha: negative gradient.
    gap = np.sum(valid * (np.asarray(log_prob) + target_entropy), axis=1) / valid.sum()
    np.testing.assert_array_equal(np.sign(grad), -np.sign(gap))


def test_a_list_of_hidden_sizes_describes_the_same_networks():
    """The inits are jitted with the description as a static (hashed) argument: a list of sizes
    must work as the tuple does, and equal descriptions share one compiled init."""
    listed = Networks(num_agents=A, num_phases=P, agent_obs_size=O, agent_action_size=ACT, hidden_sizes=[4])
    assert listed == NETS and hash(listed) == hash(NETS)
    key = jax.random.PRNGKey(7)
    jax.tree.map(np.testing.assert_array_equal, listed.init_critic(key), NETS.init_critic(key))
