"""Scripted policies for the tray scene: baselines and sanity checks for the metrics.

`hold_level(env)` is a PD controller that lifts the tray to p0 and keeps it level, reading only
each agent's own observation (decentralized, like the learned actors). It ignores the ball, so
it scores high lift reward and little target reward: the reference point for "the lift metric
measures something".
"""

from __future__ import annotations

import jax.numpy as jnp

from envs.tray_balance import TrayBalance

GRAVITY = 9.81


def hold_level(env: TrayBalance, kp: float = 300.0, kd: float = 60.0, kr: float = 40.0, kw: float = 6.0):
    """policy(obs (..., 2*43)) -> actions (..., 12) in [-1, 1].

    Each agent computes the force the whole tray needs (weight, a PD pull to p0, a PD torque
    to level it) and applies its share at its two anchors by the corner-sharing rule for a
    square: F_i = F/4 + (tau_x y_i - tau_y x_i) / (4 a^2), with (x_i, y_i) the anchor offsets.
    """
    cfg = env.config
    mass = cfg.tray_mass + cfg.ball_mass
    a2 = cfg.tray_half**2
    n, size = env.num_agents, env.agent_obs_size

    def policy(obs):
        o = obs.reshape(obs.shape[:-1] + (n, size))
        tray_rel, quat = o[..., 13:16], o[..., 16:20]
        vel, angvel = o[..., 20:23], o[..., 23:26]
        lift_err = o[..., 33:36]
        rotvec = 2.0 * quat[..., 1:4]  # small angles; w >= 0 in the obs
        force = kp * lift_err - kd * vel  # (..., n, 3) world
        force = force.at[..., 2].add(mass * GRAVITY)
        torque = -kr * rotvec - kw * angvel
        anchors = o[..., 37:43].reshape(o.shape[:-1] + (2, 3)) - tray_rel[..., None, :]  # offsets from centre
        share = jnp.broadcast_to(force[..., None, :] / 4.0, anchors.shape)
        fz = (torque[..., None, 0] * anchors[..., 1] - torque[..., None, 1] * anchors[..., 0]) / (4 * a2)
        per_anchor = share.at[..., 2].add(fz)  # (..., n, 2, 3)
        return jnp.clip(per_anchor / cfg.action_scale, -1.0, 1.0).reshape(obs.shape[:-1] + (n * 6,))

    return policy
