"""The compiled training loop: `make_trainer(cfg, env)` -> pure `init`, `run_chunk`, `evaluate`.

One iteration = one env step of every copy (uniform random actions until `learning_starts`
env steps were collected), one replay insert, `updates_per_step` gradient updates, auto-reset.
`run_chunk` is a `lax.scan` of `chunk_iterations` iterations inside one `jax.jit`; Python only
sees the state between chunks. MSAC and C-MSAC share all of it: MSAC is the learner with one
critic set (P = 1) trained on sum_k msac_weights[k] r_k + msac_bias, and no phase selection.

Shapes: N = train.num_envs, A = num_agents, P = learner phases, K = env phases, B = batch.

`run_chunk` metrics (scalars; update metrics are means over the chunk's updates, NaN if none):
loss/critic, loss/actor, loss/alpha, q/mean, entropy, alpha/agent{i}, J/phase{k} (mean over
agents), phase_fraction/phase{k} (share of agent-updates that selected phase k),
threshold/phase{k} (constraint phases only), train/return_phase{k} (mean over episodes completed
in the chunk of sum_t r_k / T; NaN if none), train/episode_length (their mean length in steps; NaN
if none), train/episodes, env_steps, updates (totals so far).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, Callable, Optional

import jax
import jax.numpy as jnp
import optax
from brax.envs.base import Env, State
from flax import struct

from cmsac_jax import losses
from cmsac_jax.acting import where_copies, rollout
from cmsac_jax.config import Config, ConfigError
from cmsac_jax.hyperparams import Hyperparams
from cmsac_jax.networks import Networks, Params, join_agents, split_agents
from cmsac_jax.phases import constraint_threshold, estimate_returns, select_phase
from cmsac_jax.replay import ReplayBuffer, Transition, init_buffer, insert, sample


@struct.dataclass
class LearnerState:
    actor_params: Params  # leaves (A, ...)
    critic_params: Params  # leaves (A, P, 2, ...)
    target_critic_params: Params  # leaves (A, P, 2, ...)
    actor_opt_state: Any  # Adam moments of actor_params
    critic_opt_state: Any  # Adam state per (agent, phase): count (A, P), moments (A, P, 2, ...)
    alpha_opt_state: Any
    log_alpha: jax.Array  # (A,)


@struct.dataclass
class TrainState:
    learner: LearnerState
    env_state: State  # leaves (N, ...)
    episode_return: jax.Array  # (N, K) running sum_t r_k of the current episodes
    episode_length: jax.Array  # int32 (N,)
    replay: ReplayBuffer
    rng: jax.Array  # raw uint32 (2,) key
    env_steps: jax.Array  # int32 (): transitions collected, summed over copies
    updates: jax.Array  # int32 (): gradient updates done
    hparams: Hyperparams


@dataclass(frozen=True)
class Trainer:
    """Pure functions built from a static config. `chunk` is the un-jitted `run_chunk`, for
    callers that compose it (e.g. `jax.jit(jax.vmap(trainer.chunk))` in a sweep)."""

    init: Callable[[jax.Array, Hyperparams], TrainState]
    chunk: Callable[[TrainState], tuple[TrainState, dict]]
    run_chunk: Callable[[TrainState], tuple[TrainState, dict]]
    evaluate: Callable[[TrainState, jax.Array], dict]
    # evaluate's parts, un-jitted, each (state, key) -> its share of evaluate's dict: the training
    # env's rollout, then (with eval_variants) the variants' rollout. On a GPU the runner compiles
    # them as programs of their own, side by side; evaluate is them merged, as one program.
    eval_parts: tuple[Callable[[TrainState, jax.Array], dict], ...]
    policy: Callable[..., jax.Array]
    actor_params: Callable[[TrainState], Params]  # the part of the state evaluation needs
    # (learner, replay, key, hp) -> (learner, metrics): one iteration's G updates (benchmarks)
    learn: Callable
    # (learner, batch, init_obs, key, hp) -> (learner, metrics): one gradient update (benchmarks)
    update: Callable
    steps: UpdateSteps  # the parts of one update, for benchmarks that time each alone
    nets: Networks
    num_phases: int  # learner phases P (1 for MSAC)


@dataclass(frozen=True)
class UpdateSteps:
    """The parts of one gradient update, in the order `update` runs them (it is made of these):
    select (J_k and the phase, with its `phase_masks`), then `after_select`, which is critic, actor,
    alpha and polyak (the target critics). Each is traced under algo.matmul_precision, like the
    update. Benchmarks time them alone (benchmarks/update_parts.py); their signatures are those of
    `make_trainer`'s functions of these names (`select_step`, `critic_step`, ...)."""

    select: Callable
    phase_masks: Callable
    after_select: Callable
    critic: Callable
    actor: Callable
    alpha: Callable
    polyak: Callable


def _masked_mean(values: jax.Array, weights: jax.Array) -> jax.Array:
    n = jnp.sum(weights)
    return jnp.where(n > 0, jnp.sum(values * weights) / jnp.maximum(n, 1e-9), jnp.nan)


# algo.matmul_precision -> the jax matmul precision the networks are traced under.
_PRECISIONS = {"default": None, "bfloat16": "BF16_BF16_F32"}


def _under_precision(fn: Callable, precision: Optional[str]) -> Callable:
    """`fn` traced with jax's default matmul precision set to `precision` (None: unchanged)."""
    if precision is None:
        return fn

    @functools.wraps(fn)
    def wrapped(*args, **kwargs):
        with jax.default_matmul_precision(precision):
            return fn(*args, **kwargs)

    return wrapped


def check_backend(cfg: Config, backend: Optional[str] = None) -> None:
    """Refuses settings that the backend (default: jax's) cannot run, naming the key and the fix."""
    backend = backend or jax.default_backend()
    if cfg.algo.matmul_precision == "bfloat16" and backend == "cpu":
        raise ConfigError(
            "algo.matmul_precision: 'bfloat16' needs a GPU (XLA's CPU backend does not round matmul operands to "
            "bfloat16, and refuses the preset for some shapes); on a CPU use --set algo.matmul_precision=default"
        )
    if cfg.algo.network_kernel == "pallas" and backend != "gpu":
        raise ConfigError(
            "algo.network_kernel: 'pallas' needs a GPU (it compiles Triton kernels; on a CPU they would run in "
            "Pallas' interpreter, far slower); use --set algo.network_kernel=xla"
        )


def make_trainer(cfg: Config, env: Env, eval_variants: Optional[tuple[Env, tuple[str, ...]]] = None) -> Trainer:
    """The pure functions of training `cfg` on `env`.

    eval_variants: (venv, names), to evaluate on variants of the task besides the one trained on
    (unseen paths, say): ``venv.reset(rng, family)`` starts an episode of variant ``names[family]``.
    `evaluate` then runs, besides its own rollout on `env`, the same eval_episodes episodes (the
    same reset keys) of every variant in one rollout of `venv`, and reports variant i under the
    names of env's evaluation as eval/<names[i]>/...; env's own numbers are unchanged. venv must
    have env's agents, observation and action sizes, phases and episode length.
    """
    algo, train = cfg.algo, cfg.train
    num_agents, num_env_phases = env.num_agents, env.num_phases
    if eval_variants is not None:
        venv, names = eval_variants
        same = ("observation_size", "action_size", "num_agents", "num_phases", "episode_length")
        differ = [a for a in same if getattr(venv, a) != getattr(env, a)]
        if differ or not names or len(set(names)) != len(names):
            raise ValueError(f"eval_variants: the variants' env must match the training env in {', '.join(same)} "
                             f"and name each variant once; differs in {differ or 'none'}, names {tuple(names)}")
    msac = algo.name == "msac"
    num_phases = 1 if msac else num_env_phases
    if msac and len(algo.msac_weights) != num_env_phases:
        raise ValueError(
            f"algo.msac_weights: has {len(algo.msac_weights)} entries but the env has {num_env_phases} phases"
        )
    horizon = algo.constraint_horizon or env.episode_length
    target_entropy = float(algo.target_entropy if algo.target_entropy is not None else -env.agent_action_size)
    nets = Networks(num_agents, num_phases, env.agent_obs_size, env.agent_action_size, tuple(algo.hidden_sizes),
                    kernel=algo.network_kernel, critic_inputs=algo.critic_inputs)
    adam = optax.scale_by_adam()
    # Constraint critics estimate J_k against a threshold made of reward alone (Eq. 5), so by
    # default they learn the reward return; the objective's critic is always soft (Eq. 3).
    soft = 1.0 if algo.soft_constraint_critics else 0.0
    entropy_weights = jnp.asarray([soft] * (num_phases - 1) + [1.0], jnp.float32)  # (P,)
    per_phase = lambda f: jax.vmap(jax.vmap(f))  # over the (A, P) axes of critic pytrees

    def learner_rewards(phase_rewards: jax.Array, hp: Hyperparams) -> jax.Array:
        """(B, K) env phase rewards -> (B, P) rewards of the learner's critic sets."""
        if msac:
            # elementwise, not a matmul: the weights stay exact under any matmul precision
            return (jnp.sum(phase_rewards * hp.msac_weights, axis=-1) + hp.msac_bias)[:, None]
        return phase_rewards

    def thresholds(hp: Hyperparams) -> jax.Array:
        """(P - 1,) d_k of the constraint phases."""
        return jnp.full((num_phases - 1,), constraint_threshold(hp.constraint_reward, hp.gamma, horizon))

    def policy(actor_params: Params, obs: jax.Array, key: Optional[jax.Array] = None) -> jax.Array:
        """Flat obs (..., A*agent_obs) -> flat actions (..., A*agent_action); key None: tanh(mean)."""
        obs_agents = split_agents(obs, num_agents)
        if key is None:
            return join_agents(nets.deterministic_actions(actor_params, obs_agents))
        return join_agents(nets.sample_actions(actor_params, obs_agents, key)[0])

    # The networks' matmuls only: env.step and env.reset (physics, IK) keep full precision.
    precision = _PRECISIONS[algo.matmul_precision]
    policy = _under_precision(policy, precision)

    def init(key: jax.Array, hp: Hyperparams) -> TrainState:
        k_actor, k_critic, k_env, k_rng = jax.random.split(key, 4)
        actor_params = nets.init_actor(k_actor)
        critic_params = nets.init_critic(k_critic)
        log_alpha = jnp.full((num_agents,), jnp.log(hp.init_alpha))
        learner = LearnerState(
            actor_params=actor_params,
            critic_params=critic_params,
            target_critic_params=jax.tree.map(jnp.copy, critic_params),
            actor_opt_state=adam.init(actor_params),
            critic_opt_state=per_phase(adam.init)(critic_params),
            alpha_opt_state=adam.init(log_alpha),
            log_alpha=log_alpha,
        )
        return TrainState(
            learner=learner,
            env_state=jax.vmap(env.reset)(jax.random.split(k_env, train.num_envs)),
            episode_return=jnp.zeros((train.num_envs, num_env_phases)),
            episode_length=jnp.zeros((train.num_envs,), jnp.int32),
            replay=init_buffer(train.buffer_capacity, env.observation_size, env.action_size, num_env_phases),
            rng=k_rng,
            env_steps=jnp.zeros((), jnp.int32),
            updates=jnp.zeros((), jnp.int32),
            hparams=hp,
        )

    def phase_masks(phase: jax.Array):
        """Each agent's phase (A,) -> (selected one-hot (A, P), phase_mask (A, P) of the critics an
        update trains, as algo.critic_update says)."""
        selected = jax.nn.one_hot(phase, num_phases)  # (A, P)
        return selected, selected if algo.critic_update == "selected" else jnp.ones_like(selected)

    def select_step(learner: LearnerState, init_obs: jax.Array, key: jax.Array, hp: Hyperparams):
        """J_k on the m reset states (Eq. 6) and each agent's phase (Eq. 7): (returns (A, P), phase (A,),
        and its `phase_masks`)."""
        returns = estimate_returns(nets, learner.critic_params, learner.actor_params, init_obs, key)  # (A, P)
        phase = select_phase(returns, thresholds(hp), algo.violated_choice)  # (A,)
        return (returns, phase, *phase_masks(phase))

    def critic_step(learner: LearnerState, batch: Transition, phase_mask: jax.Array, key: jax.Array, hp: Hyperparams):
        """The critics' Adam step on Eqs. 2/3 (8 through phase_mask): (critic_params, critic_opt_state, aux)."""
        (_, critic_aux), critic_grads = jax.value_and_grad(losses.critic_loss, has_aux=True)(
            learner.critic_params, nets, learner.target_critic_params, learner.actor_params, learner.log_alpha,
            batch, learner_rewards(batch.phase_rewards, hp), phase_mask, hp.gamma, key, entropy_weights,
        )
        critic_steps, critic_opt = per_phase(adam.update)(critic_grads, learner.critic_opt_state)
        critic_params = jax.tree.map(lambda p, u: p - hp.critic_lr * u, learner.critic_params, critic_steps)
        # Phases left out of this update keep their parameters AND their Adam state.
        critic_params = where_copies(phase_mask > 0, critic_params, learner.critic_params)
        critic_opt = where_copies(phase_mask > 0, critic_opt, learner.critic_opt_state)
        return critic_params, critic_opt, critic_aux

    def actor_step(learner: LearnerState, against: Params, batch: Transition, phase: jax.Array, key: jax.Array,
                   hp: Hyperparams):
        """The actors' Adam step on Eq. 1 against the critics `against`: (actor_params, actor_opt_state, aux)."""
        (_, actor_aux), actor_grads = jax.value_and_grad(losses.actor_loss, has_aux=True)(
            learner.actor_params, nets, against, learner.log_alpha, batch, phase, key
        )
        actor_steps, actor_opt = adam.update(actor_grads, learner.actor_opt_state)
        actor_params = jax.tree.map(lambda p, u: p - hp.actor_lr * u, learner.actor_params, actor_steps)
        return actor_params, actor_opt, actor_aux

    def alpha_step(learner: LearnerState, log_prob: jax.Array, batch: Transition, hp: Hyperparams):
        """The temperatures' Adam step: (log_alpha, alpha_opt_state, aux)."""
        (_, alpha_aux), alpha_grad = jax.value_and_grad(losses.alpha_loss, has_aux=True)(
            learner.log_alpha, log_prob, batch, target_entropy
        )
        step, alpha_opt = adam.update(alpha_grad, learner.alpha_opt_state)
        return learner.log_alpha - hp.alpha_lr * step, alpha_opt, alpha_aux

    def polyak_step(target_params: Params, critic_params: Params, hp: Hyperparams) -> Params:
        """The target critics moved a fraction tau toward the critics."""
        return jax.tree.map(lambda t, p: t + hp.tau * (p - t), target_params, critic_params)

    def after_select(learner: LearnerState, batch: Transition, phase: jax.Array, phase_mask: jax.Array,
                     k_critic: jax.Array, k_actor: jax.Array, hp: Hyperparams):
        """The update once the phase is chosen: critic, actor, alpha, polyak, in that order:
        (the new learner, (critic aux, actor aux, alpha aux))."""
        critic_params, critic_opt, critic_aux = critic_step(learner, batch, phase_mask, k_critic, hp)
        against = critic_params if algo.actor_critics == "updated" else learner.critic_params
        actor_params, actor_opt, actor_aux = actor_step(learner, against, batch, phase, k_actor, hp)
        log_alpha, alpha_opt, alpha_aux = alpha_step(learner, actor_aux["log_prob"], batch, hp)
        target = polyak_step(learner.target_critic_params, critic_params, hp)
        new = LearnerState(actor_params, critic_params, target, actor_opt, critic_opt, alpha_opt, log_alpha)
        return new, (critic_aux, actor_aux, alpha_aux)

    def update(learner: LearnerState, batch: Transition, init_obs: jax.Array, key: jax.Array, hp: Hyperparams):
        """One gradient update: estimate_returns, select_phase, critic, actor, alpha, polyak."""
        k_returns, k_critic, k_actor = jax.random.split(key, 3)
        returns, phase, selected, phase_mask = select_step(learner, init_obs, k_returns, hp)
        new, (critic_aux, actor_aux, alpha_aux) = after_select(learner, batch, phase, phase_mask, k_critic, k_actor, hp)

        metrics = {
            "loss/critic": critic_aux["loss/critic"],
            "loss/actor": actor_aux["loss/actor"],
            "loss/alpha": alpha_aux["loss/alpha"],
            "q/mean": critic_aux["q/mean"],
            "entropy": alpha_aux["entropy"],
        }
        alpha = jnp.exp(new.log_alpha)
        metrics.update({f"alpha/agent{i}": alpha[i] for i in range(num_agents)})
        mean_returns, fraction = jnp.mean(returns, axis=0), jnp.mean(selected, axis=0)
        for k in range(num_phases):
            metrics[f"J/phase{k}"] = mean_returns[k]
            metrics[f"phase_fraction/phase{k}"] = fraction[k]
        return new, metrics

    update = _under_precision(update, precision)
    steps = UpdateSteps(*(_under_precision(f, precision) for f in (
        select_step, phase_masks, after_select, critic_step, actor_step, alpha_step, polyak_step)))

    def learn(learner: LearnerState, replay: ReplayBuffer, key: jax.Array, hp: Hyperparams):
        """updates_per_step updates; the m reset states for estimate_returns are drawn once here."""
        k_init, k_updates = jax.random.split(key)
        init_obs = jax.vmap(env.reset)(jax.random.split(k_init, algo.num_init_states)).obs  # (m, A*agent_obs)

        # Each update draws and gathers its own batch inside the scan. Drawing every batch ahead
        # of the scan (session 12: a shorter chain of dependent kernels, the same numbers) made
        # the update 0.89x as fast on an H100 (docs/bench/gpu-2026-12-21-s34/).
        def one(learner, k):
            k_sample, k_update = jax.random.split(k)
            return update(learner, sample(replay, k_sample, algo.batch_size), init_obs, k_update, hp)

        learner, metrics = jax.lax.scan(one, learner, jax.random.split(k_updates, train.updates_per_step),
                                        unroll=train.update_unroll)
        return learner, jax.tree.map(jnp.mean, metrics)

    def iteration(state: TrainState, _):
        hp = state.hparams
        rng, k_act, k_random, k_reset, k_learn = jax.random.split(state.rng, 5)
        env_state = state.env_state
        explore = jax.random.uniform(k_random, (train.num_envs, env.action_size), minval=-1.0, maxval=1.0)
        action = jnp.where(
            state.env_steps < train.learning_starts, explore, policy(state.learner.actor_params, env_state.obs, k_act)
        )  # (N, A*agent_action)
        stepped = jax.vmap(env.step)(env_state, action)
        valid = 1.0 - stepped.info["discard"]  # (N,)
        phase_rewards = stepped.info["phase_rewards"]  # (N, K)
        transition = Transition(
            obs=env_state.obs,
            action=action,
            phase_rewards=phase_rewards,
            next_obs=stepped.obs,
            terminated=stepped.done * (1.0 - stepped.info["truncation"]),
            valid=valid,
        )
        replay = insert(state.replay, transition)
        env_steps = state.env_steps + train.num_envs

        done = stepped.done > 0  # (N,)
        counted = jnp.where((valid[:, None] > 0) & jnp.isfinite(phase_rewards), phase_rewards, 0.0)
        episode_return = state.episode_return + counted
        episode_length = state.episode_length + 1
        completed = jnp.sum(done)
        return_sum = jnp.sum(jnp.where(done[:, None], episode_return, 0.0), axis=0) / env.episode_length  # (K,)
        length_sum = jnp.sum(jnp.where(done, episode_length, 0))
        episode_return = jnp.where(done[:, None], 0.0, episode_return)
        episode_length = jnp.where(done, 0, episode_length)
        fresh = jax.vmap(env.reset)(jax.random.split(k_reset, train.num_envs))
        env_state = where_copies(done, fresh, stepped)

        do_update = env_steps >= train.learning_starts
        _, metric_shapes = jax.eval_shape(learn, state.learner, replay, k_learn, hp)
        skip = lambda learner: (learner, jax.tree.map(lambda s: jnp.zeros(s.shape, s.dtype), metric_shapes))
        learner, metrics = jax.lax.cond(do_update, lambda l: learn(l, replay, k_learn, hp), skip, state.learner)

        new_state = state.replace(
            learner=learner, env_state=env_state, episode_return=episode_return, episode_length=episode_length,
            replay=replay, rng=rng, env_steps=env_steps,
            updates=state.updates + do_update.astype(jnp.int32) * train.updates_per_step,
        )
        return new_state, (metrics, do_update.astype(jnp.float32), completed, return_sum, length_sum)

    def chunk(state: TrainState) -> tuple[TrainState, dict]:
        state, (metrics, updated, completed, return_sum, length_sum) = jax.lax.scan(
            iteration, state, None, length=train.chunk_iterations
        )
        out = {k: _masked_mean(v, updated) for k, v in metrics.items()}
        for k in range(num_phases - 1):
            out[f"threshold/phase{k}"] = thresholds(state.hparams)[k]
        episodes = jnp.sum(completed)
        totals = jnp.sum(return_sum, axis=0)  # (K,)
        for k in range(num_env_phases):
            out[f"train/return_phase{k}"] = jnp.where(episodes > 0, totals[k] / jnp.maximum(episodes, 1), jnp.nan)
        out["train/episode_length"] = jnp.where(episodes > 0, jnp.sum(length_sum) / jnp.maximum(episodes, 1), jnp.nan)
        out["train/episodes"] = episodes
        out["env_steps"] = state.env_steps
        out["updates"] = state.updates
        return state, out

    def eval_means(result, copies: slice, prefix: str) -> dict:
        t = env.episode_length
        out = {f"{prefix}return_phase{k}": jnp.mean(result.phase_returns[copies, k]) / t for k in range(num_env_phases)}
        out.update({f"{prefix}{name}": jnp.mean(v[copies]) / t for name, v in result.metric_sums.items()})
        out[f"{prefix}episode_length"] = jnp.mean(result.length[copies].astype(jnp.float32))
        return out

    def eval_keys(key: jax.Array) -> tuple[jax.Array, jax.Array]:
        """The evaluation's reset keys (one per episode) and its rollout key: every part uses the same."""
        k_reset, k_rollout = jax.random.split(key)
        return jax.random.split(k_reset, train.eval_episodes), k_rollout

    def eval_act(state: TrainState):
        actor_params = state.learner.actor_params
        return lambda obs, _: policy(actor_params, obs)

    def evaluate_env(state: TrainState, key: jax.Array) -> dict:
        """eval_episodes episodes from fresh resets, deterministic policy, T = episode_length."""
        keys, k_rollout = eval_keys(key)
        result = rollout(env, eval_act(state), jax.vmap(env.reset)(keys), env.episode_length, k_rollout)
        return eval_means(result, slice(None), "eval/")

    def evaluate_variants(state: TrainState, key: jax.Array) -> dict:
        """The same episodes (the same reset keys) of every variant, in one rollout of venv."""
        venv, names = eval_variants
        keys, k_rollout = eval_keys(key)
        e = train.eval_episodes
        family = jnp.repeat(jnp.arange(len(names), dtype=jnp.int32), e)
        reset_states = jax.vmap(venv.reset)(jnp.concatenate([keys] * len(names)), family)
        result = rollout(venv, eval_act(state), reset_states, env.episode_length, k_rollout)
        out = {}
        for i, name in enumerate(names):
            out.update(eval_means(result, slice(i * e, (i + 1) * e), f"eval/{name}/"))
        return out

    eval_parts = (evaluate_env,) if eval_variants is None else (evaluate_env, evaluate_variants)

    def evaluate(state: TrainState, key: jax.Array) -> dict:
        """Every part of the evaluation in one program: the training env's, then the variants'."""
        return {k: v for part in eval_parts for k, v in part(state, key).items()}

    return Trainer(
        init=jax.jit(init),
        chunk=chunk,
        run_chunk=jax.jit(chunk, donate_argnums=0),
        evaluate=jax.jit(evaluate),
        eval_parts=eval_parts,
        policy=policy,
        actor_params=lambda state: state.learner.actor_params,
        learn=learn,
        update=update,
        steps=steps,
        nets=nets,
        num_phases=num_phases,
    )
