"""The Pallas stacked-MLP kernels against plain jnp layers: values and gradients, and the
networks' passes with `kernel="pallas"` against the flax ones. On a CPU the kernels run in
Pallas' interpreter; on a GPU (the same file, run on the device) they are the Triton kernels,
whose TF32 matmuls round like XLA's."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cmsac_jax import fused_mlp
from cmsac_jax.networks import Networks

GPU = jax.default_backend() == "gpu"
RTOL = 2e-2 if GPU else 1e-5  # TF32 on a GPU (10-bit mantissa products), exact float32 on a CPU


def reference(layers, x):
    return fused_mlp.plain_mlp(layers, x, precision="highest")


def random_layers(key, num_stack, sizes):
    keys = jax.random.split(key, 2 * len(sizes))
    return [(jax.random.normal(keys[2 * i], (num_stack, d_in, d_out)) / np.sqrt(d_in),
             0.1 * jax.random.normal(keys[2 * i + 1], (num_stack, d_out)))
            for i, (d_in, d_out) in enumerate(zip(sizes[:-1], sizes[1:]))]


def close(a, b):
    """Largest error relative to the largest magnitude of b."""
    return float(jnp.max(jnp.abs(a - b)) / (jnp.max(jnp.abs(b)) + 1e-12))


def assert_gradients_close(loss, layers, *args):
    """The kernels' gradients against the `highest`-precision reference's, within RTOL plus 1.5x
    the distance of XLA's own plain layers at its default precision from the same reference. On a
    GPU, TF32 products put XLA's own gradients of these losses up to 14% (of the largest magnitude) off
    the reference (session 41, docs/bench/gpu-2026-12-24-s41/: the kernels' are as far), so a bare
    2% would fail XLA itself; a backward pass that is wrong is off by the gradient's whole size. On a
    CPU, where XLA's products are exact float32, that distance is 0 and is not computed."""
    grad = lambda fn: jax.tree.leaves(jax.grad(loss(fn), argnums=tuple(range(1 + len(args))))(layers, *args))
    got, want = grad(fused_mlp.stacked_mlp), grad(reference)
    xla = grad(lambda layers, x: fused_mlp.plain_mlp(layers, x)) if GPU else want
    for a, b, c in zip(got, want, xla):
        assert a.shape == b.shape
        assert close(a, b) < RTOL + 1.5 * close(c, b)


@pytest.mark.parametrize("num_stack, num_groups, rows, sizes", [
    (8, 1, 40, (98, 256, 256, 1)),  # the critics of 2 agents x 2 phases x twins on the J_k states
    (4, 2, 70, (98, 64, 32, 1)),  # each agent's twins on its own rows; rows not a whole tile
    (2, 2, 100, (43, 256, 256, 12)),  # the actors
])
def test_values_and_gradients_match_plain_layers(num_stack, num_groups, rows, sizes):
    layers = random_layers(jax.random.PRNGKey(0), num_stack, sizes)
    x = jax.random.normal(jax.random.PRNGKey(1), (num_groups, rows, sizes[0]))
    y = fused_mlp.stacked_mlp(layers, x)
    assert y.shape == (num_stack, rows, sizes[-1])
    assert close(y, reference(layers, x)) < RTOL

    assert_gradients_close(lambda fn: lambda layers, x: jnp.sum(jnp.sin(fn(layers, x))), layers, x)


def test_whole_width_products_give_the_same_values_and_gradients(monkeypatch):
    """TUNING full_k: each output chunk one product over the whole input width, the layer's
    output going through the saved activations to the next layer."""
    monkeypatch.setitem(fused_mlp.TUNING, "full_k", 1)
    monkeypatch.setitem(fused_mlp.TUNING, "chunk", 32)
    layers = random_layers(jax.random.PRNGKey(2), 4, (20, 64, 32, 3))
    x = jax.random.normal(jax.random.PRNGKey(3), (2, 24, 20))
    assert close(fused_mlp.stacked_mlp(layers, x), reference(layers, x)) < RTOL
    assert_gradients_close(lambda fn: lambda layers: jnp.sum(jnp.sin(fn(layers, x))), layers)


def test_tuning_values_the_kernels_cannot_use_are_refused_by_name():
    assert fused_mlp.parse_tuning(" tile=16, num_warps=8") == {"tile": 16, "num_warps": 8}
    for bad in ("tile16", "chunks=32", "tile=abc", "chunk=48", "tile=8"):
        with pytest.raises(ValueError, match="CMSAC_PALLAS_TUNING"):
            fused_mlp.parse_tuning(bad)


def test_networks_give_the_same_passes_with_either_kernel():
    kw = dict(num_agents=2, num_phases=2, agent_obs_size=5, agent_action_size=3, hidden_sizes=(32, 16))
    xla, pallas = Networks(**kw), Networks(**kw, kernel="pallas")
    actor = xla.init_actor(jax.random.PRNGKey(0))
    critic = xla.init_critic(jax.random.PRNGKey(1))
    obs = jax.random.normal(jax.random.PRNGKey(2), (2, 3, 7, 5))  # agents, then two batch axes
    for a, b in zip(xla.actor_dist(actor, obs), pallas.actor_dist(actor, obs)):
        assert a.shape == b.shape == (2, 3, 7, 3)
        assert close(b, a) < RTOL
    flat_obs = jax.random.normal(jax.random.PRNGKey(3), (9, 10))
    flat_act = jax.random.normal(jax.random.PRNGKey(4), (9, 6))
    a, b = xla.q_values(critic, flat_obs, flat_act), pallas.q_values(critic, flat_obs, flat_act)
    assert a.shape == b.shape == (2, 2, 2, 9)
    assert close(b, a) < RTOL
    twins = jax.tree.map(lambda p: p[:, 1], critic)  # each agent's phase-1 twins
    joint = jax.random.normal(jax.random.PRNGKey(5), (2, 9, 6))  # each agent's own joint action
    a, b = xla.per_agent_twin_q(twins, flat_obs, joint), pallas.per_agent_twin_q(twins, flat_obs, joint)
    assert a.shape == b.shape == (2, 2, 9)
    assert close(b, a) < RTOL
    a, b = xla.per_agent_q_values(critic, flat_obs, joint), pallas.per_agent_q_values(critic, flat_obs, joint)
    assert a.shape == b.shape == (2, 2, 2, 9)
    assert close(b, a) < RTOL
    assert close(a[:, 1], xla.per_agent_twin_q(twins, flat_obs, joint)) < RTOL
    shared = dataclasses.replace(xla, critic_inputs="shared")  # one copy of an input for the critics that share it
    assert close(shared.per_agent_q_values(critic, flat_obs, joint), a) < RTOL
    assert close(shared.q_values(critic, flat_obs, flat_act), xla.q_values(critic, flat_obs, flat_act)) < RTOL
    # the actor loss's gradient path: through the critic into the action
    g = lambda nets: jax.grad(lambda j: jnp.sum(nets.per_agent_q_values(critic, flat_obs, j)))(joint)
    assert close(g(pallas), g(xla)) < RTOL


def test_hidden_sizes_the_kernel_cannot_tile_are_refused_before_any_work():
    from cmsac_jax.config import ConfigError, load

    with pytest.raises(ConfigError, match=r"algo.hidden_sizes: .*'pallas' needs powers of two.*network_kernel=xla"):
        load("configs/default.yaml", ["algo.network_kernel=pallas", "algo.hidden_sizes=[48,48]"])
    assert fused_mlp.supported((16, 256)) and not fused_mlp.supported((8, 256))
