"""End-to-end learning on the toy lift-and-tilt task (see cmsac_jax/toy.py for its optimum)."""

import dataclasses

import jax
import numpy as np
import pytest

from cmsac_jax import Hyperparams, make_trainer
from cmsac_jax.config import AlgoConfig, Config, TrainConfig
from cmsac_jax.toy import ToyLiftTilt

ENV = ToyLiftTilt(episode_length=16)
# gamma 0.8 and a long constraint horizon make d ~ r0 / (1 - gamma), the value a critic
# bootstrapping through truncation converges to; tau 0.02 lets the toy critics converge fast.
CFG = Config(
    algo=AlgoConfig(hidden_sizes=(32, 32), batch_size=64, num_init_states=16, gamma=0.8, tau=0.02,
                    constraint_horizon=200, actor_lr=1e-3, critic_lr=1e-3, alpha_lr=1e-3),
    train=TrainConfig(num_envs=16, learning_starts=512, buffer_capacity=20_000, chunk_iterations=250,
                      eval_episodes=32),
)


def train(cfg, chunks, seed=0):
    trainer = make_trainer(cfg, ENV)
    state = trainer.init(jax.random.PRNGKey(seed), Hyperparams.from_config(cfg.algo))
    history = []
    for _ in range(chunks):
        state, metrics = trainer.run_chunk(state)
        history.append({**metrics, **trainer.evaluate(state, jax.random.PRNGKey(1))})
    return trainer, state, [{k: float(v) for k, v in h.items()} for h in history]


@pytest.fixture(scope="module")
def cmsac_history():
    return train(CFG, chunks=16)[2]


def test_cmsac_first_satisfies_the_constraint(cmsac_history):
    # A fresh policy violates the lift constraint (r_lift ~ 0.08), so phase 0 is optimized first.
    assert cmsac_history[0]["phase_fraction/phase0"] == 1.0
    assert cmsac_history[2]["eval/return_phase0"] > 0.9


def test_cmsac_then_improves_the_objective_within_the_constraint(cmsac_history):
    last = cmsac_history[-4:]
    assert np.mean([h["phase_fraction/phase1"] for h in last]) > 0.1
    # Holding lift only (a0 = a1) gives r_tilt = 0.5; the constrained optimum is 0.68.
    assert np.mean([h["eval/return_phase1"] for h in last]) > 0.56
    assert np.mean([h["eval/return_phase0"] for h in last]) > 0.85


def test_msac_runs_through_the_same_trainer_and_ignores_the_constraint():
    # An objective-only combined reward: MSAC tilts fully and drops the lift.
    cfg = dataclasses.replace(CFG, algo=dataclasses.replace(CFG.algo, name="msac", msac_weights=(0.0, 1.0), msac_bias=0.0))
    trainer, state, history = train(cfg, chunks=6)
    assert trainer.num_phases == 1
    assert all(x.shape[:3] == (2, 1, 2) for x in jax.tree.leaves(state.learner.critic_params))
    assert "threshold/phase0" not in history[-1] and history[-1]["phase_fraction/phase0"] == 1.0
    assert history[-1]["eval/return_phase1"] > 0.8
    assert history[-1]["eval/return_phase0"] < 0.5
