"""The tray-balancing env against SPEC section 1 and the learner's contract.

One env and one jitted step are shared by the module; hand-made states go
through that same compiled step.
"""

import dataclasses
import os
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from brax.envs.wrappers import training as brax_training
from mujoco import mjx

import envs
from envs.tray_balance import METRIC_KEYS


@pytest.fixture(scope="module")
def env():
    return envs.make("tray_balance", trajectory="ellipse")


@pytest.fixture(scope="module")
def reset(env):
    return jax.jit(env.reset)


@pytest.fixture(scope="module")
def step(env):
    return jax.jit(env.step)


@pytest.fixture(scope="module")
def start(reset):
    return reset(jax.random.PRNGKey(0))


def hover_action(env):
    """Each anchor pushes up a quarter of the tray's and ball's weight."""
    cfg = env.config
    up = (cfg.tray_mass + cfg.ball_mass) * 9.81 / 4 / cfg.action_scale
    return jnp.tile(jnp.array([0.0, 0.0, up]), 4)


def with_qpos(state, qpos=None, qvel=None):
    ps = state.pipeline_state
    data = ps.data
    if qpos is not None:
        data = data.replace(qpos=jnp.asarray(qpos, jnp.float32))
    if qvel is not None:
        data = data.replace(qvel=jnp.asarray(qvel, jnp.float32))
    return state.replace(pipeline_state=ps.replace(data=data))


def quat_about(axis, angle):
    axis = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])


def terms(s):
    return {
        k: float(s.metrics[k]) for k in ("term_ball_edge", "term_ground", "term_anchor_low", "term_nonfinite")
    }


# -- construction and contract ------------------------------------------------


def test_unknown_override_is_rejected_with_allowed_keys():
    with pytest.raises(ValueError, match="tray_mas.*allowed:.*tray_mass"):
        envs.make("tray_balance", tray_mas=3.0)


def test_unknown_trajectory_is_rejected_with_names():
    with pytest.raises(ValueError, match="circle.*ellipse.*s_curve.*square"):
        envs.make("tray_balance", trajectory="circle")


def test_config_class_lists_every_override():
    cfg_cls = envs.config_class("tray_balance")
    assert cfg_cls is envs.TrayBalanceConfig
    assert dataclasses.is_dataclass(cfg_cls)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg_cls().tray_mass = 1.0
    assert envs.TRAJECTORIES == ("ellipse", "s_curve", "square", "triangle")
    assert envs.TRAINING_TRAJECTORIES == ("ellipse", "s_curve")


def test_contract_sizes(env, start):
    assert env.num_agents == 2 and env.agent_action_size == 6
    assert env.num_phases == 2 and env.episode_length == 500
    assert env.action_size == 12
    assert env.observation_size == 2 * env.agent_obs_size
    assert start.obs.shape == (env.observation_size,)
    assert env.agent_observations(start).shape == (2, env.agent_obs_size)
    assert start.info["phase_rewards"].shape == (2,)
    assert set(start.metrics) == set(METRIC_KEYS)
    assert abs(env.dt - 0.02) < 1e-9  # 50 Hz control


def test_reset_is_level_at_rest_with_ball_near_centre(env, start):
    qpos = np.asarray(start.pipeline_state.data.qpos)
    np.testing.assert_allclose(qpos[:7], [0, 0, 0.95, 1, 0, 0, 0], atol=1e-6)
    assert np.all(np.asarray(start.pipeline_state.data.qvel) == 0)
    assert np.max(np.abs(qpos[7:9])) <= env.config.ball_start_noise
    assert float(start.done) == 0 and float(start.info["steps"]) == 0
    np.testing.assert_allclose(env._lift_target, [0, 0, 1.05], atol=1e-6)


def test_observations_are_per_agent_and_order_one(env, start, step):
    s = step(start, hover_action(env))
    obs = env.agent_observations(s)
    assert np.all(np.isfinite(obs)) and np.max(np.abs(obs)) < 2.0
    # Shared part identical, own anchors differ: agent 0 holds the -x corners.
    np.testing.assert_array_equal(obs[0, :37], obs[1, :37])
    assert np.all(obs[0, [37, 40]] < 0) and np.all(obs[1, [37, 40]] > 0)


# -- termination ---------------------------------------------------------------


def test_nominal_state_does_not_terminate(env, start, step):
    s = step(start, hover_action(env))
    assert float(s.done) == 0
    assert not any(terms(s).values())


def test_ball_leaving_edge_terminates(env, start, step):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[7] = env.config.tray_half - 0.5 * env.config.ball_radius  # near the rim
    s = step(with_qpos(start, qpos), hover_action(env))
    assert terms(s)["term_ball_edge"] == 1 and float(s.done) == 1
    assert float(s.info["truncation"]) == 0


def test_ball_falling_off_tray_terminates(env, start, step):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[7:10] = [0.6, 0.0, 0.7]  # beside the tray, below its surface
    s = step(with_qpos(start, qpos), hover_action(env))
    assert terms(s)["term_ball_edge"] == 1 and float(s.done) == 1


def test_ball_on_ground_terminates(env, start, step):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[7:10] = [1.5, 0.0, env.config.ball_radius]
    s = step(with_qpos(start, qpos), hover_action(env))
    assert terms(s)["term_ground"] == 1 and float(s.done) == 1


def test_tray_on_ground_terminates(env, start, step):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[2], qpos[9] = 0.011, 0.05
    s = step(with_qpos(start, qpos), hover_action(env))
    assert terms(s)["term_ground"] == 1 and float(s.done) == 1


def test_anchor_below_limit_terminates(env, start, step):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[3:7] = quat_about([0, 1, 0], np.radians(20))  # -x corners drop 0.14 m
    s = step(with_qpos(start, qpos), hover_action(env))
    assert terms(s) == {"term_ball_edge": 0, "term_ground": 0, "term_anchor_low": 1, "term_nonfinite": 0}
    assert float(s.done) == 1


def test_zero_action_tray_falls_and_episode_terminates(env, start, step):
    s = start
    for _ in range(20):
        s = step(s, jnp.zeros(12))
        if float(s.done):
            break
    assert float(s.done) == 1 and terms(s)["term_anchor_low"] == 1
    assert float(s.pipeline_state.data.qpos[2]) < env.config.start_height - 0.05
    assert float(s.info["truncation"]) == 0


def test_truncation_at_T_is_marked_separately_from_termination(env, start, step):
    last = jnp.float32(env.episode_length - 1)
    s = start.replace(
        pipeline_state=start.pipeline_state.replace(steps=last), info={**start.info, "steps": last}
    )
    s = step(s, hover_action(env))
    assert float(s.info["steps"]) == env.episode_length
    assert float(s.done) == 1 and float(s.info["truncation"]) == 1
    assert float(s.metrics["truncated"]) == 1
    assert not any(terms(s).values())
    # Terminated on the last step: termination wins, no truncation.
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[3:7] = quat_about([0, 1, 0], np.radians(20))
    s = start.replace(pipeline_state=start.pipeline_state.replace(steps=last))
    s = step(with_qpos(s, qpos), hover_action(env))
    assert float(s.done) == 1 and float(s.info["truncation"]) == 0


def test_nonfinite_physics_is_terminated_and_never_returned(env, start, step):
    good = step(start, hover_action(env))
    qvel = np.array(good.pipeline_state.data.qvel)
    qvel[6] = np.nan
    for s in (
        step(with_qpos(good, qvel=qvel), hover_action(env)),
        step(good, jnp.full(12, jnp.nan, jnp.float32)),  # float32 like the actions: no recompile
        step(with_qpos(good, qvel=qvel).replace(obs=good.obs * np.nan), hover_action(env)),
    ):
        assert float(s.done) == 1 and float(s.info["discard"]) == 1
        assert float(s.metrics["term_nonfinite"]) == 1
        for leaf in jax.tree.leaves(s):
            if jnp.issubdtype(leaf.dtype, jnp.inexact):
                assert np.all(np.isfinite(leaf))
    assert float(good.info["discard"]) == 0


# -- rewards -------------------------------------------------------------------


def test_rewards_match_hand_computation(env, start):
    qpos = np.array(start.pipeline_state.data.qpos, np.float64)
    q_t = quat_about([1, 2, 0], 0.3)
    qpos[0:7] = [0.05, -0.02, 1.0, *q_t]
    qpos[7:10] = [0.1, 0.12, 1.05]
    ps = with_qpos(start, qpos).pipeline_state
    r = {k: float(v) for k, v in env.rewards(ps).items()}
    p_t, p_b = qpos[0:3], qpos[7:10]
    r_dist = np.exp(-5 * np.sum((p_t - [0, 0, 1.05]) ** 2))
    r_ang = np.exp(-20 * (1 - q_t[0] ** 2))
    # Target in the world: tray pose applied to the tray-frame target.
    w, x, y, z = q_t
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    s_t = p_t + rot @ np.asarray(ps.target)
    r_target = np.exp(-25 * np.sum((p_b - s_t) ** 2))
    r_lift = 0.8 * r_dist + 0.2 * r_ang
    np.testing.assert_allclose(
        [r["r_dist"], r["r_ang"], r["r_lift"], r["r_target"], r["r_msac"]],
        [r_dist, r_ang, r_lift, r_target, 0.85 * r_lift + 0.16 * r_target - 0.1],
        rtol=1e-5,
    )


def test_rewards_reach_one_at_the_targets(env, start):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[2] = 1.05
    ps = with_qpos(start, qpos).pipeline_state
    qpos[7:10] = np.asarray(env.target_world(ps))
    r = env.rewards(with_qpos(start, qpos).pipeline_state)
    for k in ("r_dist", "r_ang", "r_lift", "r_target"):
        assert float(r[k]) == pytest.approx(1.0, abs=1e-5)


def test_step_reports_team_phase_rewards_and_metrics(env, start, step):
    s = step(start, hover_action(env))
    m = s.metrics
    np.testing.assert_allclose(s.info["phase_rewards"], [m["r_lift"], m["r_target"]])
    assert float(s.reward) == pytest.approx(float(m["r_msac"]))
    assert float(m["on_target"]) == float(m["r_target"] > 0.95)
    assert set(m) == set(METRIC_KEYS)
    assert all(v.dtype == jnp.float32 and v.shape == () for v in m.values())
    assert float(s.info["steps"]) == 1


# -- forces, disturbances, arms -------------------------------------------------


def test_forces_act_at_anchor_points(env, start):
    qpos = np.array(start.pipeline_state.data.qpos)
    qpos[3:7] = quat_about([0.3, 1, 0.2], 0.4)
    force = np.random.default_rng(0).normal(size=(4, 3)) * 30
    d = start.pipeline_state.data.replace(qpos=jnp.asarray(qpos, jnp.float32))
    d = jax.jit(lambda d: mjx.com_pos(env.sys, mjx.kinematics(env.sys, d)))(d)
    anchors = env.anchors(d.qpos)
    expected = sum(mjx.apply_ft(env.sys, d, force[i], jnp.zeros(3), anchors[i], 1) for i in range(4))
    np.testing.assert_allclose(env.mechanics.anchor_qfrc(d.qpos, force), expected, rtol=1e-4, atol=1e-3)
    assert abs(float(expected[4])) > 1.0  # off-centre forces make torque


def test_disturbance_scale_in_info_kicks_the_tray(env, start, step):
    quiet = step(start, hover_action(env))
    kicked = step(
        start.replace(info={**start.info, "disturbance_scale": jnp.float32(0.5)}), hover_action(env)
    )
    assert float(start.info["disturbance_scale"]) == 0.0
    dq = np.abs(np.asarray(kicked.pipeline_state.data.qvel) - np.asarray(quiet.pipeline_state.data.qvel))
    assert dq[:6].max() > 0.05
    assert not np.array_equal(kicked.info["rng"], start.info["rng"])


def test_arms_do_not_change_the_physics(env, start, step):
    # The physics model holds only floor, tray and ball; the arms model's
    # geoms never collide.
    assert env.mj_model.ngeom == 3
    assert np.all(env.arms.mj_model.geom_contype == 0)
    assert np.all(env.arms.mj_model.geom_conaffinity == 0)
    bent = start.replace(
        pipeline_state=start.pipeline_state.replace(arm_qpos=start.pipeline_state.arm_qpos + 0.7)
    )
    a, b = start, bent
    for _ in range(3):
        a, b = step(a, hover_action(env)), step(b, hover_action(env))
    np.testing.assert_array_equal(a.pipeline_state.data.qpos, b.pipeline_state.data.qpos)
    np.testing.assert_array_equal(a.pipeline_state.data.qvel, b.pipeline_state.data.qvel)
    assert not np.array_equal(a.pipeline_state.arm_qpos, b.pipeline_state.arm_qpos)


def test_arms_follow_the_anchors(env, start, step):
    s = start
    act = hover_action(env) + jnp.tile(jnp.array([0.0, 0.0, 0.02]), 4)  # rise
    for _ in range(10):
        s = step(s, act)
    assert float(s.pipeline_state.data.qpos[2]) > 0.96
    assert float(s.metrics["ik_residual_pos"]) < 0.005
    assert float(s.metrics["ik_residual_rot"]) < 0.05


# -- batching and brax wrappers --------------------------------------------------


def test_reset_batch_of_40(env):
    states = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(1), 40))
    assert states.obs.shape == (40, env.observation_size)
    a = states.pipeline_state.path_params
    assert a.shape == (40, 2) and np.all((a >= 0.1) & (a <= 0.3))
    assert len(np.unique(np.asarray(a[:, 0]))) == 40


@pytest.fixture(scope="module")
def wrapped(env):
    w = brax_training.wrap(env, episode_length=4)
    return w, jax.jit(w.reset), jax.jit(w.step)


def test_brax_wrap_drives_the_env_and_auto_resets(env, wrapped):
    w, w_reset, w_step = wrapped
    s = w_reset(jax.random.split(jax.random.PRNGKey(2), 3))
    act = jnp.broadcast_to(hover_action(env), (3, 12))
    for i in range(5):
        s = w_step(s, act)
        if i == 3:
            assert np.all(np.asarray(s.done) == 1)
            assert np.all(np.asarray(s.info["truncation"]) == 1)
            # Auto-reset puts the start state back.
            np.testing.assert_allclose(s.pipeline_state.data.qpos[:, 2], 0.95)
    # One count per step (brax's wrapper and the env do not both count).
    assert np.all(np.asarray(s.info["steps"]) == 1)
    assert np.all(np.asarray(s.pipeline_state.steps) == 1)
    assert s.obs.shape == (3, env.observation_size)


def test_vmapped_batch_steps_without_recompiling(env, wrapped):
    w, w_reset, w_step = wrapped
    s = w_reset(jax.random.split(jax.random.PRNGKey(3), 3))
    act = jnp.broadcast_to(hover_action(env), (3, 12))
    for _ in range(3):
        s = w_step(s, act)
    assert w_step._cache_size() == 1


# -- rendering -------------------------------------------------------------------


def test_render_returns_frames_of_the_scene():
    code = (
        "import jax, numpy as np, envs\n"
        "from envs import rendering\n"
        "env = envs.make('tray_balance')\n"
        "s = env.reset(jax.random.PRNGKey(0))\n"
        "f = rendering.render(env, [s, s], height=120, width=160)\n"
        "assert len(f) == 2 and f[0].shape == (120, 160, 3) and f[0].dtype == np.uint8\n"
        "assert f[0].std() > 10\n"
    )
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    proc = subprocess.run(
        [sys.executable, "-c", code],
        cwd=root,
        capture_output=True,
        text=True,
        env={**os.environ, "MUJOCO_GL": "egl", "PYTHONPATH": root},
        timeout=120,
    )
    if proc.returncode and "OpenGL context" in proc.stderr:
        pytest.skip("no EGL here: " + proc.stderr.strip().splitlines()[-1])
    assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize("name", ["s_curve", "square", "triangle"])
def test_every_trajectory_builds_and_starts_its_target_on_the_path(name):
    from envs import trajectories

    env = envs.make("tray_balance", trajectory=name)
    s = env.reset(jax.random.PRNGKey(0))
    np.testing.assert_allclose(
        s.pipeline_state.target[:2], trajectories.PATHS[name](jnp.float32(0.0)), atol=1e-6
    )
    assert s.obs.shape == (env.observation_size,)


def test_an_env_over_several_paths_starts_each_episode_as_that_paths_own_env_would(env):
    names = ("square", "ellipse")
    several = envs.make("tray_balance", trajectory=names)
    keys = jax.random.split(jax.random.PRNGKey(5), 64)
    for i, own_env in enumerate([envs.make("tray_balance", trajectory="square"), env]):
        own = jax.jit(jax.vmap(own_env.reset))(keys)
        chosen = jax.jit(jax.vmap(several.reset))(keys, jnp.full((64,), i))
        np.testing.assert_array_equal(chosen.obs, own.obs)  # ball, target and all
        np.testing.assert_array_equal(chosen.pipeline_state.target, own.pipeline_state.target)
        assert np.all(chosen.pipeline_state.path_params["family"] == i)
    drawn = jax.jit(jax.vmap(several.reset))(keys).pipeline_state.path_params["family"]
    assert set(np.asarray(drawn).tolist()) == {0, 1}, "without a family, each episode draws one"
    with pytest.raises(ValueError, match="one path family"):
        envs.make("tray_balance", trajectory="square").reset(keys[0], family=1)
    with pytest.raises(ValueError, match="families are 0..1"):
        several.reset(keys[0], family=2)


def _jitted_calls(jaxpr, name):
    """The jaxprs of the jitted calls named `name` anywhere inside `jaxpr`."""
    found = []
    for eqn in jaxpr.eqns:
        if eqn.params.get("name") == name:
            found.append(eqn.params["jaxpr"])
        for sub in jax.extend.core.jaxprs_in_params(eqn.params):
            found += _jitted_calls(sub, name)
    return found


def test_envs_of_one_scene_step_through_one_trace_of_the_physics_and_ik(env):
    # the evaluation on unseen paths (another env, over other paths) and another episode length
    # change nothing of the scene: their steps reuse the training env's trace of physics and IK
    several = envs.make("tray_balance", trajectory=("square", "ellipse"), episode_length=env.episode_length + 1)
    assert several.mechanics is env.mechanics
    assert envs.make("tray_balance", n_substeps=4).mechanics is not env.mechanics, "another scene, its own"
    action = jax.ShapeDtypeStruct((env.action_size,), jnp.float32)
    steps = [jax.make_jaxpr(e.step)(jax.eval_shape(e.reset, jax.random.PRNGKey(0)), action).jaxpr
             for e in (env, several)]
    (ours,), (theirs,) = (_jitted_calls(j, "_advance") for j in steps)
    assert ours is theirs
    # one trace of the arms' kinematics serves the IK step and the IK residual of the metrics
    kinematics = _jitted_calls(steps[0], "arm_kinematics")
    assert len(kinematics) == 2 and kinematics[0] is kinematics[1]


_LARGE_BATCH_SCAN = """
import jax, jax.numpy as jnp
import envs
from mujoco import mjx
env = envs.make("tray_balance")
data = jax.vmap(lambda _: env._data0)(jnp.arange(512))
step = jax.vmap(lambda d: mjx.step(env.sys, d))
run = jax.jit(lambda d: jax.lax.scan(lambda d, _: (step(d), None), d, None, length=3)[0])
jax.block_until_ready(run(data))
print("finished")
"""


def test_large_batch_scan_finishes_on_cpu():
    # XLA:CPU deadlocked on this program at times (most tries, on 2 cores) until envs sets
    # its workaround flag; a hang shows up here as the timeout, not as a frozen suite.
    env_vars = {k: v for k, v in os.environ.items() if k != "XLA_FLAGS"}
    env_vars["JAX_PLATFORMS"] = "cpu"
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", _LARGE_BATCH_SCAN], capture_output=True, text=True,
                             timeout=240, env=env_vars, cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        assert out.returncode == 0 and "finished" in out.stdout, out.stderr[-2000:]
