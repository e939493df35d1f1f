"""The compiled trainer: counters, metrics, replay contents, vmapped sweeps, rollouts."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cmsac_jax import Hyperparams, make_trainer, parallel, rollout
from cmsac_jax.config import AlgoConfig, Config, ConfigError, TrainConfig
from cmsac_jax.training import check_backend
from cmsac_jax.toy import ToyLiftTilt

ENV = ToyLiftTilt(episode_length=16, terminate_below=-0.5)
CFG = Config(
    algo=AlgoConfig(hidden_sizes=(16, 16), batch_size=32, num_init_states=8),
    train=TrainConfig(num_envs=4, learning_starts=32, buffer_capacity=256, chunk_iterations=20,
                      updates_per_step=2, eval_episodes=4),
)


@pytest.fixture(scope="module")
def trainer():
    return make_trainer(CFG, ENV)


@pytest.fixture(scope="module")
def hp():
    return Hyperparams.from_config(CFG.algo)


@pytest.fixture(scope="module")
def one_chunk(trainer, hp):
    state = trainer.init(jax.random.PRNGKey(0), hp)
    return trainer.run_chunk(state)


def test_state_holds_only_arrays_with_stacked_agent_and_phase_axes(trainer, hp):
    state = trainer.init(jax.random.PRNGKey(0), hp)
    leaves = jax.tree.leaves(state)
    assert all(isinstance(x, jax.Array) for x in leaves)
    assert state.rng.dtype == jnp.uint32
    for leaf in jax.tree.leaves(state.learner.critic_params):
        assert leaf.shape[:3] == (2, 2, 2)
    for leaf in jax.tree.leaves(state.learner.actor_params):
        assert leaf.shape[0] == 2
    assert state.learner.log_alpha.shape == (2,)


def test_chunk_counters_and_metric_keys(one_chunk):
    _, metrics = one_chunk
    assert int(metrics["env_steps"]) == 20 * 4
    # Updates start once 32 transitions exist: iterations 8..20, 2 updates each.
    assert int(metrics["updates"]) == 13 * 2
    for key in ("loss/critic", "loss/actor", "loss/alpha", "alpha/agent0", "alpha/agent1", "J/phase0", "J/phase1",
                "threshold/phase0", "phase_fraction/phase0", "phase_fraction/phase1", "train/return_phase0",
                "train/return_phase1", "train/episodes"):
        assert key in metrics, key
        assert np.isfinite(metrics[key]) or key.startswith("train/return"), key
    np.testing.assert_allclose(metrics["phase_fraction/phase0"] + metrics["phase_fraction/phase1"], 1.0, rtol=1e-6)
    np.testing.assert_allclose(metrics["threshold/phase0"], 0.9 * (1 - 0.99**16) / 0.01, rtol=1e-5)


def test_replay_marks_terminations_but_not_truncations(one_chunk):
    state, _ = one_chunk
    data = state.replay.data
    lift = np.asarray(data.action).mean(axis=1)
    terminated = np.asarray(data.terminated)[: int(state.replay.size)]
    np.testing.assert_array_equal(terminated, (lift < -0.5)[: terminated.size].astype(np.float32))
    assert terminated.sum() > 0
    # Copies that survive 16 steps truncate: their last transitions are stored with terminated = 0.
    assert np.all(terminated[15 * 4:16 * 4][lift[15 * 4:16 * 4] >= -0.5] == 0)


def test_no_recompilation_on_second_chunk(trainer, hp):
    state = trainer.init(jax.random.PRNGKey(1), hp)
    state, _ = trainer.run_chunk(state)
    before = trainer.run_chunk._cache_size()
    state, _ = trainer.run_chunk(state)
    assert trainer.run_chunk._cache_size() == before == 1


def test_vmap_over_hparams_matches_unbatched(trainer, hp):
    settings = [hp, hp.replace_values(actor_lr=1e-3, critic_lr=1e-3, gamma=0.9, tau=0.05, init_alpha=0.3)]
    keys = jnp.stack([jax.random.PRNGKey(2), jax.random.PRNGKey(3)])
    batched_hp = jax.tree.map(lambda *x: jnp.stack(x), *settings)
    batched = jax.jit(jax.vmap(trainer.init))(keys, batched_hp)
    batched, batched_metrics = jax.jit(jax.vmap(trainer.chunk))(batched)
    for i, setting in enumerate(settings):
        state, metrics = trainer.run_chunk(trainer.init(keys[i], setting))
        np.testing.assert_allclose(batched_metrics["loss/critic"][i], metrics["loss/critic"], rtol=1e-4, atol=1e-5)
        for a, b in zip(jax.tree.leaves(jax.tree.map(lambda x: x[i], batched.learner)), jax.tree.leaves(state.learner)):
            np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-5)
        np.testing.assert_allclose(batched.replay.data.action[i], state.replay.data.action, rtol=1e-4, atol=1e-5)


def test_policy_shapes_and_determinism(trainer, hp):
    state = trainer.init(jax.random.PRNGKey(0), hp)
    obs = jnp.zeros((3, 5, ENV.observation_size))
    det = trainer.policy(state.learner.actor_params, obs)
    assert det.shape == (3, 5, ENV.action_size)
    np.testing.assert_array_equal(det, trainer.policy(state.learner.actor_params, obs))
    sampled = trainer.policy(state.learner.actor_params, obs, jax.random.PRNGKey(0))
    assert sampled.shape == det.shape and np.all(np.abs(sampled) <= 1)


def test_evaluate_reports_phase_returns_and_metrics(trainer, hp):
    state = trainer.init(jax.random.PRNGKey(0), hp)
    out = trainer.evaluate(state, jax.random.PRNGKey(1))
    assert set(out) == {"eval/return_phase0", "eval/return_phase1", "eval/lift", "eval/tilt", "eval/episode_length"}
    assert float(out["eval/episode_length"]) == 16.0  # a fresh policy acts near 0: never drops


class _ToyLiftTargets(ToyLiftTilt):
    """ToyLiftTilt over several lift targets, one per family: reset(rng, family) picks one."""

    def __init__(self, targets, **kwargs):
        super().__init__(**kwargs)
        self.targets = jnp.asarray(targets, jnp.float32)

    def reset(self, rng, family=0):
        state = super().reset(rng)
        return state.replace(info={**state.info, "lift_target": self.targets[family]})

    def step(self, state, action):
        stepped = super().step(state, action)
        r_lift = jnp.exp(-4.0 * jnp.square(stepped.metrics["lift"] - state.info["lift_target"]))
        rewards = stepped.info["phase_rewards"].at[0].set(r_lift)
        return stepped.replace(reward=jnp.sum(rewards), info={**stepped.info, "phase_rewards": rewards})


def test_eval_variants_report_each_variants_own_evaluation(trainer, hp):
    """With eval_variants, every variant's numbers (eval/<name>/...) are those its own env's
    evaluation gives, and the training env's (eval/...) are unchanged, bit for bit."""
    variants = _ToyLiftTargets((0.3, 0.8), episode_length=16, terminate_below=-0.5)
    both = make_trainer(CFG, ENV, eval_variants=(variants, ("low", "same")))
    low = make_trainer(CFG, ToyLiftTilt(episode_length=16, lift_target=0.3, terminate_below=-0.5))
    state = trainer.init(jax.random.PRNGKey(0), hp)
    key = jax.random.PRNGKey(7)
    out = both.evaluate(state, key)
    own, low_own = trainer.evaluate(state, key), low.evaluate(state, key)
    assert set(out) == set(own) | {k.replace("eval/", f"eval/{v}/") for k in own for v in ("low", "same")}
    for k in own:
        np.testing.assert_array_equal(out[k], own[k], err_msg=k)
        np.testing.assert_allclose(out[k.replace("eval/", "eval/low/")], low_own[k], rtol=1e-5, err_msg=k)
        np.testing.assert_allclose(out[k.replace("eval/", "eval/same/")], own[k], rtol=1e-5, err_msg=k)
    assert float(out["eval/low/return_phase0"]) != pytest.approx(float(out["eval/return_phase0"]), rel=1e-3)
    # the runner compiles the two parts as programs of their own (compile_loop; they compile side
    # by side): the training env's numbers, then the variants', each as evaluate gives them
    _, _, _, _, parts = parallel.compile_loop(parallel.make_mesh(CFG.train), both, False, (jax.random.PRNGKey(0), hp))
    first, second = [p(state, key) for p in parts]
    assert set(first) == set(own) and set(second) == set(out) - set(own)
    for k, v in {**first, **second}.items():
        np.testing.assert_allclose(v, out[k], rtol=1e-6, err_msg=k)
    with pytest.raises(ValueError, match="episode_length"):
        make_trainer(CFG, ENV, eval_variants=(_ToyLiftTargets((0.8,), episode_length=8), ("short",)))


def test_runner_logs_evaluate_s_numbers_with_the_parts_compiled_apart(tmp_path, monkeypatch):
    """On a GPU the runner compiles the evaluation's parts as programs of their own
    (`runner.eval_parts_apart`). In a sweep (its runs vmapped, each part a vmapped program) every
    run's logged evaluation is still evaluate's, as one program, on that run's state and key,
    training path and variant alike."""
    from cmsac_jax import config as config_lib, runner
    from cmsac_jax.sweep import train_sweep

    monkeypatch.setattr(runner, "eval_parts_apart", lambda: True)
    compiled, compile_programs = [], runner.compile_programs
    monkeypatch.setattr(runner, "compile_programs", lambda programs: (compiled.append(sorted(programs)),
                                                                      compile_programs(programs))[1])
    variants = _ToyLiftTargets((0.3,), episode_length=16, terminate_below=-0.5)
    make = lambda c, e: make_trainer(c, e, eval_variants=(variants, ("low",)))
    cfg = config_lib.load(None, [
        "algo.hidden_sizes=[16,16]", "algo.batch_size=32", "algo.num_init_states=8", "train.num_envs=4",
        "train.learning_starts=32", "train.buffer_capacity=256", "train.chunk_iterations=20",
        "train.updates_per_step=2", "train.eval_episodes=4", "train.total_env_steps=80", "train.eval_every=80",
        "sweep.seed=[3,4]"])
    result = train_sweep(cfg, ENV, str(tmp_path / "sweep"), make, Hyperparams.from_config, progress=False,
                         plot=False)
    assert compiled == [["chunk", "evaluate", "evaluate_variants", "init"]]
    evaluate = make(cfg, ENV).evaluate
    lasts = [r.rows[-1] for r in result.runs]
    assert lasts[0]["eval/low/return_phase0"] != lasts[1]["eval/low/return_phase0"]  # each run's own numbers
    for i, seed in enumerate((3, 4)):
        last = result.runs[i].rows[-1]
        assert last["env_steps"] == last["eval/env_steps"] == 80
        state = jax.tree.map(lambda x: x[i], result.state)
        want = evaluate(state, jax.random.fold_in(jax.random.split(jax.random.PRNGKey(seed))[1], 80))
        assert "eval/low/return_phase0" in want
        for k, v in want.items():
            assert last[k] == pytest.approx(float(v), rel=1e-6), (seed, k)


def test_rollout_counts_steps_after_termination_as_zero():
    env = ENV
    reset = jax.vmap(env.reset)(jax.random.split(jax.random.PRNGKey(0), 3))
    # Copy 0 drops at once (lift -1), copies 1-2 hold lift 0.8 for the whole episode.
    policy = lambda obs, key: jnp.array([[-1.0, -1.0], [0.8, 0.8], [0.8, 0.8]])
    result = jax.jit(lambda s, k: rollout(env, policy, s, 16, k, state_copies=(0, 2)))(reset, jax.random.PRNGKey(1))
    np.testing.assert_array_equal(result.length, [1, 16, 16])
    np.testing.assert_array_equal(result.terminated, [True, False, False])
    np.testing.assert_array_equal(result.done, [True, True, True])  # copies 1-2 truncate at T
    r_drop = np.exp(-4 * 1.8**2)
    np.testing.assert_allclose(result.phase_returns[:, 0], [r_drop, 16.0, 16.0], rtol=1e-5)
    np.testing.assert_allclose(result.metric_sums["lift"], [-1.0, 12.8, 12.8], rtol=1e-5)
    assert result.alive.shape == (16, 3) and float(result.alive[1:, 0].sum()) == 0
    assert result.states.obs.shape == (16, 2, env.observation_size), "the listed copies' states, step by step"
    assert not np.array_equal(result.states.obs[:, 0], result.states.obs[:, 1]), "copy 0 dropped, copy 2 held"


def test_selected_critic_update_leaves_other_phases_untouched(hp):
    cfg = Config(algo=dataclasses.replace(CFG.algo, critic_update="selected"), train=CFG.train)
    trainer = make_trainer(cfg, ENV)
    init = trainer.init(jax.random.PRNGKey(4), hp)
    initial_critics = jax.tree.map(np.asarray, init.learner.critic_params)
    state, metrics = trainer.run_chunk(init)
    # Fresh critics estimate J ~ 0 < d, so every update selects the constraint phase 0.
    assert float(metrics["phase_fraction/phase0"]) == 1.0
    counts = np.asarray(state.learner.critic_opt_state.count)  # (A, P)
    np.testing.assert_array_equal(counts, [[26, 0], [26, 0]])
    for before, after in zip(jax.tree.leaves(initial_critics), jax.tree.leaves(state.learner.critic_params)):
        np.testing.assert_array_equal(before[:, 1], after[:, 1])
        assert not np.array_equal(before[:, 0], after[:, 0])


def _dots(text: str) -> list[str]:
    return [line for line in text.splitlines() if "dot_general" in line]


class _ToyWithMatmul(ToyLiftTilt):
    """The toy env with one matrix product in reset and one in step, standing in for physics
    matmuls; their shapes (5 x 7 and 5 x 11 operands) are ones no network has."""

    def reset(self, rng):
        state = super().reset(rng)
        return state.replace(reward=state.reward + 0.0 * jnp.sum(jnp.ones((5, 11)) @ jnp.ones((11, 3))))

    def step(self, state, action):
        state = super().step(state, action)
        return state.replace(reward=state.reward + 0.0 * jnp.sum(jnp.ones((5, 7)) @ jnp.ones((7, 3))))


def test_bfloat16_matmuls_reach_the_networks_but_not_the_env(hp):
    env = _ToyWithMatmul(episode_length=16, terminate_below=-0.5)
    cfg = Config(algo=dataclasses.replace(CFG.algo, matmul_precision="bfloat16"), train=CFG.train)
    trainer = make_trainer(cfg, env)
    state = trainer.init(jax.random.PRNGKey(0), hp)
    dots = _dots(jax.jit(trainer.chunk).lower(state).as_text())
    is_env = lambda d: "tensor<5x7xf32>" in d or "tensor<5x11xf32>" in d
    env_dots = [d for d in dots if is_env(d)]
    net_dots = [d for d in dots if not is_env(d)]
    assert any("5x7x" in d for d in env_dots) and any("5x11x" in d for d in env_dots) and net_dots
    assert not any("bf16" in d for d in env_dots), env_dots
    assert all("lhs_precision_type = bf16" in d and "accumulation_type = f32" in d for d in net_dots), net_dots[:3]
    default = make_trainer(dataclasses.replace(cfg, algo=CFG.algo), env)
    assert not any("bf16" in d for d in _dots(jax.jit(default.chunk).lower(state).as_text()))


def _with(cfg: Config, **changes) -> Config:
    """cfg with "section.key" values replaced."""
    for dotted, value in changes.items():
        section, key = dotted.split(".")
        cfg = dataclasses.replace(cfg, **{section: dataclasses.replace(getattr(cfg, section), **{key: value})})
    return cfg


@pytest.mark.parametrize("base, lever", [
    ({}, {"train.update_unroll": 2}),
    ({"algo.critic_update": "selected"}, {"train.update_unroll": 2}),
    ({}, {"algo.network_kernel": "pallas"}),  # on a CPU its kernels run in Pallas' interpreter
    ({}, {"algo.critic_inputs": "shared"}),  # the default is per_critic_selected
])
def test_speed_variants_give_the_same_learner(trainer, hp, one_chunk, base, lever):
    """Unrolling the update scan, the Pallas kernels for the networks, or the critics' shared
    inputs change the program but not the result."""
    state, _ = one_chunk  # a replay with rows in it, so the updates move the learner
    key = jax.random.PRNGKey(6)
    reference = make_trainer(_with(CFG, **base), ENV) if base else trainer
    variant = make_trainer(_with(CFG, **base, **lever), ENV)
    learner = reference.init(jax.random.PRNGKey(0), hp).learner
    a, metrics_a = jax.jit(reference.learn)(learner, state.replay, key, hp)
    b, metrics_b = jax.jit(variant.learn)(learner, state.replay, key, hp)
    assert not np.allclose(a.critic_params["params"]["Dense_0"]["kernel"],
                           learner.critic_params["params"]["Dense_0"]["kernel"])
    for x, y in zip(jax.tree.leaves(a), jax.tree.leaves(b)):
        np.testing.assert_allclose(x, y, rtol=1e-5, atol=1e-6)
    assert set(metrics_a) == set(metrics_b)
    for k in metrics_a:
        np.testing.assert_allclose(metrics_a[k], metrics_b[k], rtol=1e-5, atol=1e-6, err_msg=k)


def test_actor_critics_previous_steps_the_actor_against_the_critics_before_their_step(hp, one_chunk):
    """With "previous" the actor step does not see this update's critic step: it is the same
    whatever the critic learning rate; with "updated" (the default) it is not."""
    state, _ = one_chunk
    learner = state.learner
    key = jax.random.PRNGKey(8)
    frozen_critics = hp.replace(critic_lr=jnp.zeros_like(hp.critic_lr))
    cfg = _with(CFG, **{"train.updates_per_step": 1})

    def actor_after_one_update(actor_critics, hp):
        trainer = make_trainer(_with(cfg, **{"algo.actor_critics": actor_critics}), ENV)
        return jax.tree.leaves(jax.jit(trainer.learn)(learner, state.replay, key, hp)[0].actor_params)

    previous = actor_after_one_update("previous", hp)
    for x, y in zip(previous, actor_after_one_update("previous", frozen_critics)):
        np.testing.assert_allclose(x, y, rtol=1e-6, atol=1e-7)
    # at critic_lr = 0 the critics do not move, so both choices take the same actor step
    for x, y in zip(previous, actor_after_one_update("updated", frozen_critics)):
        np.testing.assert_allclose(x, y, rtol=1e-6, atol=1e-7)
    updated = actor_after_one_update("updated", hp)
    assert not all(np.allclose(x, y, rtol=1e-6, atol=1e-7) for x, y in zip(previous, updated))


def test_pallas_kernels_are_refused_off_a_gpu():
    cfg = Config(algo=dataclasses.replace(CFG.algo, network_kernel="pallas"), train=CFG.train)
    with pytest.raises(ConfigError, match="algo.network_kernel: 'pallas' needs a GPU.*network_kernel=xla"):
        check_backend(cfg, "cpu")
    check_backend(cfg, "gpu")


def test_bfloat16_is_refused_on_a_cpu_only():
    cfg = Config(algo=dataclasses.replace(CFG.algo, matmul_precision="bfloat16"), train=CFG.train)
    with pytest.raises(ConfigError, match="algo.matmul_precision: 'bfloat16' needs a GPU.*matmul_precision=default"):
        check_backend(cfg, "cpu")
    check_backend(cfg, "gpu")
    check_backend(CFG, "cpu")
