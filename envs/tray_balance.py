"""Two agents lift a tray, then tilt it so a rolling ball follows a target.

Brax env contract (``brax.envs.base.Env``) with a multi-agent view on top:
``num_agents`` = 2, each with ``agent_obs_size`` observations and 6 actions (a
3-D force at each of its two anchors). ``state.obs`` is the agents'
observations concatenated, agent-major; the centralized critic sees all of it.
The layout is documented in ``docs/environment.md``.

The pipeline state is a ``TrayState`` (physics data, arm joint angles, path
parameters, current target). Everything that must go back to its start value
on an episode reset lives there, because brax's AutoResetWrapper restores only
``pipeline_state`` and ``obs``.
"""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from brax import math as bmath
from brax.envs.base import Env, State
from flax import struct
from mujoco import mjx

from envs import ik, scene, trajectories
from envs.tray_config import PHASE_NAMES, TrayBalanceConfig

METRIC_KEYS = (
    "r_lift",
    "r_dist",
    "r_ang",
    "r_target",
    "r_msac",
    "on_target",
    "ik_residual_pos",
    "ik_residual_rot",
    "term_ball_edge",
    "term_ground",
    "term_anchor_low",
    "term_nonfinite",
    "truncated",
)


@struct.dataclass
class TrayState:
    """What brax calls the pipeline state; all of it resets with the episode."""

    data: mjx.Data  # physics: tray (qpos 0:7) and ball (qpos 7:14)
    arm_qpos: jax.Array  # (28,) arm joint angles, driven by IK
    path_params: jax.Array | dict  # per-episode trajectory parameters (with several families,
    # {"family": index, "rows": (MAX_ROWS, 2)})
    target: jax.Array  # (3,) current target, tray frame
    steps: jax.Array  # () float32 control steps since reset; the target's
    # phase is steps / T. info["steps"] mirrors it.


def _canonical(q: jax.Array) -> jax.Array:
    """q and -q are the same rotation; pick w >= 0 so the obs is continuous."""
    return jnp.where(q[0] < 0, -q, q)


class Mechanics:
    """The tray, the ball, the anchors and the arms with their IK: the part of the env that its
    paths, rewards and episode length leave alone. ``mechanics(config)`` builds one per scene in
    a process, so every env of a scene (one over other paths included, as the
    evaluation on unseen paths is) steps through one jitted ``advance``: its physics and IK are
    traced once, and batched once per batch size, for every program of the process. XLA
    inlines the call."""

    def __init__(self, p: scene.SceneParams, n_substeps: int, ik_iterations: int, ik_damping: float):
        self.n_substeps, self.ik_iterations = n_substeps, ik_iterations
        self.mj_model = mujoco.MjModel.from_xml_string(scene.physics_xml(p))
        self.sys = mjx.put_model(self.mj_model)
        self.arms_model = mujoco.MjModel.from_xml_string(scene.arms_xml(p))
        self.arms = ik.ArmKinematics(self.arms_model, scene.grip_site_names(), ik_damping)
        self.anchor_local = jnp.asarray(scene.anchor_local(p), jnp.float32)
        self.anchor_rot = jnp.asarray(scene.anchor_local_rot(p), jnp.float32)
        # the arms' joint angles holding the anchors of the tray at rest at its start height
        start_anchors = np.asarray(self.anchor_local) + np.array([0.0, 0.0, p.start_height], np.float32)
        self.arm_qpos0 = jnp.asarray(
            ik.solve_ik_numpy(
                self.arms_model, scene.grip_site_names(), start_anchors, np.asarray(self.anchor_rot), ik_damping
            ),
            jnp.float32,
        )
        self.advance = jax.jit(self._advance)

    def anchors(self, qpos: jax.Array) -> jax.Array:
        """(4, 3) anchor positions in the world."""
        rot = bmath.quat_to_3x3(qpos[3:7])
        return qpos[:3] + self.anchor_local @ rot.T

    def hand_targets(self, qpos: jax.Array) -> tuple[jax.Array, jax.Array]:
        """Where the hands must be: (4, 3) positions, (4, 3, 3) rotations."""
        rot = bmath.quat_to_3x3(qpos[3:7])
        return self.anchors(qpos), rot @ self.anchor_rot

    def anchor_qfrc(self, qpos: jax.Array, force: jax.Array) -> jax.Array:
        """Generalized force of world-frame forces (4, 3) at the anchors.

        The tray's free joint takes the net force (world frame) and the net torque
        about its centre of mass in the tray's own frame (MuJoCo's free-joint
        angular dofs are body-local): sum_i a_i x (R^T F_i).
        """
        rot = bmath.quat_to_3x3(qpos[3:7])
        torque = jnp.sum(jnp.cross(self.anchor_local, force @ rot), axis=0)
        qfrc = jnp.zeros(self.sys.nv)
        return qfrc.at[0:3].set(jnp.sum(force, axis=0)).at[3:6].set(torque)

    def physics_step(self, data: mjx.Data, force: jax.Array) -> mjx.Data:
        """One control step: n_substeps of mjx.step with the anchor forces
        re-applied at the anchors' current positions each substep."""

        def substep(d, _):
            d = d.replace(qfrc_applied=self.anchor_qfrc(d.qpos, force))
            return mjx.step(self.sys, d), None

        data, _ = jax.lax.scan(substep, data, None, length=self.n_substeps)
        return data

    def follow_anchors(self, arm_qpos: jax.Array, qpos: jax.Array) -> jax.Array:
        """ik_iterations DLS steps of the arms towards the anchors of ``qpos``."""
        tpos, trot = self.hand_targets(qpos)
        return jax.lax.fori_loop(
            0, self.ik_iterations, lambda _, q: self.arms.ik_step(q, tpos, trot), arm_qpos
        )

    def _advance(self, data: mjx.Data, arm_qpos: jax.Array, force: jax.Array) -> tuple[mjx.Data, jax.Array]:
        """One control step of the physics under the anchor forces, then the arms after the anchors."""
        data = self.physics_step(data, force)
        return data, self.follow_anchors(arm_qpos, data.qpos)


def mechanics(config: TrayBalanceConfig) -> Mechanics:
    """The one ``Mechanics`` in this process of the fields of ``config`` that it depends on (an
    env of another episode length, reward or disturbance shares it)."""
    return _mechanics(config.scene_params(), config.n_substeps, config.ik_iterations, config.ik_damping)


@functools.lru_cache(maxsize=None)
def _mechanics(p: scene.SceneParams, n_substeps: int, ik_iterations: int, ik_damping: float) -> Mechanics:
    return Mechanics(p, n_substeps, ik_iterations, ik_damping)


class TrayBalance(Env):
    """The C-MSAC tray-balancing task as a brax env."""

    num_agents = 2
    agent_action_size = 6
    num_phases = 2  # 0 = lift, 1 = target
    phase_names = PHASE_NAMES

    def __init__(self, trajectory: str | tuple[str, ...] = "ellipse", config: TrayBalanceConfig = TrayBalanceConfig()):
        """trajectory: one path family (what training uses), or a tuple of them: each episode
        then follows one family, drawn at reset or chosen with ``reset(rng, family=i)``, and
        ``pipeline_state.path_params`` is ``{"family": index, "rows": padded parameters}``
        (evaluation of every path in one program)."""
        names = (trajectory,) if isinstance(trajectory, str) else tuple(trajectory)
        bad = [t for t in names if t not in trajectories.PATHS]
        if bad or not names or len(set(names)) != len(names):
            raise ValueError(f"unknown or repeated trajectory {trajectory!r}; choose from {tuple(trajectories.PATHS)}")
        self.trajectory = trajectory
        self.trajectories = names
        self._several = not isinstance(trajectory, str)
        self.config = cfg = config
        self.scene_params = cfg.scene_params()
        self.mechanics = mech = mechanics(cfg)
        self.mj_model, self.sys, self.arms = mech.mj_model, mech.sys, mech.arms
        h, t = cfg.tray_half, cfg.tray_half_thickness
        self._tray_corners = jnp.asarray(
            [[sx * h, sy * h, sz * t] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], jnp.float32
        )  # (8, 3)
        self._start_pos = jnp.array([0.0, 0.0, cfg.start_height], jnp.float32)
        self._lift_target = self._start_pos + jnp.array([0, 0, cfg.lift_height])
        self._ball_rest_z = t + cfg.ball_radius  # ball centre, tray frame

        self._qpos0 = jnp.asarray(self.mj_model.qpos0, jnp.float32)
        self._data0 = mjx.make_data(self.sys).replace(qpos=self._qpos0)
        # one small compiled program: run op by op, the path's ops compile one by one (~0.9 s on a CPU)
        def path_and_target():
            params = self._path_params(jax.random.PRNGKey(0), 0)
            return params, self._target_local(params, 0.0)

        params0, target0 = jax.jit(path_and_target)()
        self._fallback = TrayState(self._data0, self.mechanics.arm_qpos0, params0, target0,
                                   jnp.zeros((), jnp.float32))
        # its shape only: traced, not run (running it compiles each of its ops, about a second on a CPU)
        self._agent_obs_size = int(jax.eval_shape(self._agent_obs, self._fallback).shape[-1])
        # One trace of a step per state structure serves every program of this env: the training
        # chunk's vmap and the evaluation's reuse it (vmap batches the traced step; it does not
        # run this Python again), which saves seconds of tracing per program. XLA inlines the call.
        self._jit_step = jax.jit(self._step)

    # -- sizes ------------------------------------------------------------------

    @property
    def agent_obs_size(self) -> int:
        return self._agent_obs_size

    @property
    def observation_size(self) -> int:
        return self.num_agents * self._agent_obs_size

    @property
    def action_size(self) -> int:
        return self.num_agents * self.agent_action_size

    @property
    def episode_length(self) -> int:
        return self.config.episode_length

    @property
    def backend(self) -> str:
        return "mjx"

    @property
    def dt(self) -> float:
        return self.config.physics_dt * self.config.n_substeps

    # -- geometry ---------------------------------------------------------------

    def _path_params(self, rng: jax.Array, family) -> jax.Array | dict:
        """One episode's path parameters (family: an index into self.trajectories)."""
        lo, hi = self.config.ellipse_axis_min, self.config.ellipse_axis_max
        if not self._several:
            return trajectories.sample_params(self.trajectory, rng, lo, hi)
        draws = [lambda k, name=name: trajectories.padded_params(name, k, lo, hi) for name in self.trajectories]
        family = jnp.asarray(family, jnp.int32)
        return {"family": family, "rows": jax.lax.switch(family, draws, rng)}

    def _target_local(self, params: jax.Array | dict, steps) -> jax.Array:
        """Target in the tray frame at ball-centre height above the top surface,
        so a ball resting exactly on it scores r_target = 1."""
        t = jnp.asarray(steps, jnp.float32) / self.episode_length
        if self._several:
            xy = trajectories.point_of_family(self.trajectories, params["family"], t, params["rows"])
        else:
            xy = trajectories.PATHS[self.trajectory](t, params)
        return jnp.concatenate([xy, jnp.array([self._ball_rest_z])])

    def anchors(self, qpos: jax.Array) -> jax.Array:
        """(4, 3) anchor positions in the world."""
        return self.mechanics.anchors(qpos)

    def hand_targets(self, qpos: jax.Array) -> tuple[jax.Array, jax.Array]:
        """Where the hands must be: (4, 3) positions, (4, 3, 3) rotations."""
        return self.mechanics.hand_targets(qpos)

    def target_world(self, ps: TrayState) -> jax.Array:
        qpos = ps.data.qpos
        return qpos[:3] + bmath.quat_to_3x3(qpos[3:7]) @ ps.target

    # -- physics (Mechanics: shared by every env of this scene) -----------------

    def physics_step(self, data: mjx.Data, force: jax.Array) -> mjx.Data:
        """One control step: n_substeps of mjx.step with the anchor forces
        re-applied at the anchors' current positions each substep."""
        return self.mechanics.physics_step(data, force)

    def follow_anchors(self, arm_qpos: jax.Array, qpos: jax.Array) -> jax.Array:
        """ik_iterations DLS steps of the arms towards the anchors of ``qpos``."""
        return self.mechanics.follow_anchors(arm_qpos, qpos)

    # -- observations, rewards, termination -------------------------------------

    def _agent_obs(self, ps: TrayState) -> jax.Array:
        """(num_agents, agent_obs_size); see docs/environment.md for the layout."""
        qpos, qvel = ps.data.qpos, ps.data.qvel
        p_t, q_t = qpos[0:3], qpos[3:7]
        p_b, q_b = qpos[7:10], qpos[10:14]
        rot_t = bmath.quat_to_3x3(q_t)
        rot_b = bmath.quat_to_3x3(q_b)
        v_t, w_t = qvel[0:3], rot_t @ qvel[3:6]  # world frame
        v_b, w_b = qvel[6:9], rot_b @ qvel[9:12]
        ball_local = rot_t.T @ (p_b - p_t)
        to_target = ps.target - ball_local
        to_lift = self._lift_target - p_t
        common = jnp.concatenate(
            [
                ball_local,  # 0:3
                _canonical(q_b),  # 3:7
                rot_t.T @ (v_b - v_t),  # 7:10
                rot_t.T @ w_b,  # 10:13
                p_t - self._start_pos,  # 13:16
                _canonical(q_t),  # 16:20
                v_t,  # 20:23
                w_t,  # 23:26
                ps.target,  # 26:29
                to_target,  # 29:32
                jnp.linalg.norm(to_target)[None],  # 32
                to_lift,  # 33:36
                jnp.linalg.norm(to_lift)[None],  # 36
            ]
        )
        anchors = (self.anchors(qpos) - self._start_pos).reshape(
            self.num_agents, -1
        )  # (2, 6): each agent's own two anchors
        obs = jnp.concatenate(
            [jnp.broadcast_to(common, (self.num_agents, common.shape[0])), anchors], axis=-1
        )
        return jnp.clip(obs, -self.config.obs_clip, self.config.obs_clip)

    def rewards(self, ps: TrayState) -> dict[str, jax.Array]:
        """Paper sec. 5.2 / 6.2 rewards of one state (all scalars)."""
        cfg = self.config
        qpos = ps.data.qpos
        p_t, q_t, p_b = qpos[0:3], qpos[3:7], qpos[7:10]
        r_dist = jnp.exp(-cfg.dist_scale * jnp.sum((p_t - self._lift_target) ** 2))
        # <q_T, q0> with q0 = identity is q_T's w; the square ignores q vs -q.
        r_ang = jnp.exp(-cfg.ang_scale * (1.0 - q_t[0] ** 2))
        r_lift = cfg.lift_dist_weight * r_dist + cfg.lift_ang_weight * r_ang
        r_target = jnp.exp(-cfg.target_scale * jnp.sum((p_b - self.target_world(ps)) ** 2))
        r_msac = (
            cfg.msac_lift_weight * r_lift + cfg.msac_target_weight * r_target - cfg.msac_time_weight * 1.0
        )
        return dict(r_lift=r_lift, r_dist=r_dist, r_ang=r_ang, r_target=r_target, r_msac=r_msac)

    def terminations(self, ps: TrayState) -> dict[str, jax.Array]:
        """Paper sec. 5.3 early-termination conditions, each a bool scalar."""
        cfg = self.config
        qpos = ps.data.qpos
        p_t, p_b = qpos[0:3], qpos[7:10]
        rot_t = bmath.quat_to_3x3(qpos[3:7])
        ball = rot_t.T @ (p_b - p_t)
        at_edge = jnp.max(jnp.abs(ball[:2])) > cfg.tray_half - cfg.edge_margin
        off_tray = (ball[2] < cfg.tray_half_thickness) | (
            ball[2] > self._ball_rest_z + cfg.ball_escape_height
        )
        tray_low = jnp.min(p_t[2] + self._tray_corners @ rot_t.T[:, 2])
        ground = (p_b[2] < cfg.ball_radius + cfg.ground_tolerance) | (tray_low < cfg.ground_tolerance)
        anchor_low = jnp.min(self.anchors(qpos)[:, 2]) < cfg.anchor_min_height
        return dict(term_ball_edge=at_edge | off_tray, term_ground=ground, term_anchor_low=anchor_low)

    def team_rewards(self, r: dict[str, jax.Array]) -> jax.Array:
        """(num_phases,) team reward: the mean over agents of each agent's phase
        reward. The tray is shared, so every agent's reward is the same and the
        mean equals it; the mean is kept so the definition reads as the paper's."""
        per_agent = jnp.broadcast_to(
            jnp.stack([r["r_lift"], r["r_target"]]), (self.num_agents, self.num_phases)
        )
        return jnp.mean(per_agent, axis=0)

    # -- brax API ---------------------------------------------------------------

    def reset(self, rng: jax.Array, family: jax.Array | int | None = None) -> State:
        """family: with several path families, the index of this episode's (default: drawn
        uniformly from rng). One key gives the same episode (ball, path parameters, kicks)
        whichever env over that family resets it."""
        if not self._several:
            if family is not None and not (isinstance(family, int) and family == 0):
                raise ValueError(f"family={family!r}: this env has one path family ({self.trajectory}); leave it out")
            family = 0
        elif family is None:
            family = jax.random.randint(jax.random.fold_in(rng, 1), (), 0, len(self.trajectories))
        elif isinstance(family, int) and not 0 <= family < len(self.trajectories):  # a traced one is not checked
            raise ValueError(f"family={family}: this env's families are 0..{len(self.trajectories) - 1} "
                             f"({', '.join(self.trajectories)})")
        rng, k_ball, k_path = jax.random.split(rng, 3)
        offset = jax.random.uniform(k_ball, (2,), minval=-1.0, maxval=1.0)
        qpos = self._qpos0.at[7:9].add(self.config.ball_start_noise * offset)
        data = self._data0.replace(qpos=qpos)
        params = self._path_params(k_path, family)
        zero = jnp.zeros((), jnp.float32)
        ps = TrayState(data, self.mechanics.arm_qpos0, params, self._target_local(params, 0.0), zero)
        info = dict(
            steps=zero,
            truncation=zero,
            discard=zero,
            phase_rewards=jnp.zeros((self.num_phases,), jnp.float32),
            disturbance_scale=jnp.asarray(self.config.disturbance_scale, jnp.float32),
            rng=rng,
        )
        return State(ps, self._agent_obs(ps).reshape(-1), zero, zero, {k: zero for k in METRIC_KEYS}, info)

    def step(self, state: State, action: jax.Array) -> State:
        return self._jit_step(state, action)

    def _step(self, state: State, action: jax.Array) -> State:
        cfg = self.config
        ps: TrayState = state.pipeline_state
        info = dict(state.info)
        steps = ps.steps

        # Actions: (num_agents, 6) -> one 3-D force per anchor, in anchor order.
        act = jnp.clip(jnp.reshape(action, (self.num_agents * 2, 3)), -1.0, 1.0)
        rng, key = jax.random.split(info["rng"])
        kick = jnp.where(jnp.mod(steps, cfg.disturbance_interval) == 0, info["disturbance_scale"], 0.0)
        act = act + kick * jax.random.normal(key, act.shape)
        data, arm_qpos = self.mechanics.advance(ps.data, ps.arm_qpos, cfg.action_scale * act)
        steps = steps + 1
        new = TrayState(data, arm_qpos, ps.path_params, self._target_local(ps.path_params, steps), steps)

        # A non-finite copy is terminated and replaced by the last finite state
        # (or the nominal start); its obs/reward are never non-finite.
        finite = _all_finite(new)
        was_finite = _all_finite(ps)
        fallback = jax.tree.map(lambda a, b: jnp.where(was_finite, a, b), ps, self._fallback)
        new = jax.tree.map(lambda a, b: jnp.where(finite, a, b), new, fallback)

        r = self.rewards(new)
        terms = self.terminations(new)
        res_pos, res_rot = self.arms.residual(arm_qpos, *self.hand_targets(new.data.qpos))
        nonfinite = jnp.logical_not(finite)
        terminated = terms["term_ball_edge"] | terms["term_ground"] | terms["term_anchor_low"] | nonfinite
        truncated = (steps >= cfg.episode_length) & jnp.logical_not(terminated)

        obs = self._agent_obs(new).reshape(-1)
        prev_obs = jnp.where(jnp.isfinite(state.obs), state.obs, 0.0)
        obs = jnp.where(finite, obs, prev_obs)
        keep = finite.astype(jnp.float32)
        f32 = lambda x: jnp.asarray(x, jnp.float32)
        metrics = {k: f32(v) * keep for k, v in r.items()}
        metrics.update(
            on_target=f32(r["r_target"] > cfg.on_target_threshold) * keep,
            ik_residual_pos=jnp.where(finite, jnp.max(res_pos), 0.0),
            ik_residual_rot=jnp.where(finite, jnp.max(res_rot), 0.0),
            term_nonfinite=f32(nonfinite),
            truncated=f32(truncated),
            **{k: f32(v) * keep for k, v in terms.items()},
        )
        info.update(
            truncation=f32(truncated),
            discard=f32(nonfinite),
            phase_rewards=self.team_rewards(r) * keep,
            rng=rng,
        )
        # brax's EpisodeWrapper (which marks its states with "episode_done") adds
        # one to info["steps"] after this step itself; counting here as well would
        # advance it twice.
        if "episode_done" not in info:
            info["steps"] = steps
        done = f32(terminated | truncated)
        return state.replace(
            pipeline_state=new, obs=obs, reward=metrics["r_msac"], done=done, metrics=metrics, info=info
        )

    def agent_observations(self, state: State) -> jax.Array:
        """(..., num_agents, agent_obs_size) view of ``state.obs``."""
        return state.obs.reshape(state.obs.shape[:-1] + (self.num_agents, self.agent_obs_size))


def _all_finite(ps: TrayState) -> jax.Array:
    """Whether the state that everything else derives from is finite."""
    return (
        jnp.all(jnp.isfinite(ps.data.qpos))
        & jnp.all(jnp.isfinite(ps.data.qvel))
        & jnp.all(jnp.isfinite(ps.arm_qpos))
    )
