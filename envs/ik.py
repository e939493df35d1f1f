"""Damped-least-squares IK for the humanoid arms, in JAX.

The arms are a separate MJX model (see ``envs/scene.py``): IK reads the anchor
poses from the physics state and moves the arm joints, never the reverse, so
the arms are kinematic by construction. One ``ik_step`` is

    dq = J^T (J J^T + lambda^2 I)^-1 e,    q <- clip(q + dq, joint range)

with e the stacked (position, orientation) error of every hand against its
target and J the matching (6 * n_hands, nv) Jacobian from ``mjx.jac``. It has
no loops with data-dependent length, so ``jax.grad`` goes through it.

When every hand hangs off its own chain of joints (as the humanoid arms do: a
fixed torso, 7 joints per arm), J is block-diagonal, so J J^T is too and the
step splits exactly into one 6 x 6 solve per hand instead of one
(6 * n_hands)-square solve.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx


def rotation_error(rot: jax.Array, target_rot: jax.Array) -> jax.Array:
    """World-frame rotation error of (..., 3, 3) frames: 0.5 sum_k r_k x t_k.

    Equals sin(angle) * axis of the rotation taking ``rot`` to ``target_rot``,
    i.e. the angle-axis error for small angles, and is smooth everywhere.
    """
    return 0.5 * jnp.sum(jnp.cross(jnp.swapaxes(rot, -1, -2), jnp.swapaxes(target_rot, -1, -2)), axis=-2)


def rotation_angle(rot: jax.Array, target_rot: jax.Array) -> jax.Array:
    """Angle (rad) between (..., 3, 3) frames; for metrics, not for gradients.

    atan2(sin, cos) keeps float32 precision for small angles, where arccos of
    the trace would not.
    """
    cos = (jnp.trace(jnp.swapaxes(rot, -1, -2) @ target_rot, axis1=-2, axis2=-1) - 1.0) / 2.0
    sin = jnp.linalg.norm(rotation_error(rot, target_rot), axis=-1)
    return jnp.arctan2(sin, cos)


class ArmKinematics:
    """Forward kinematics, Jacobians and the IK step of the arms model."""

    def __init__(self, mj_model: mujoco.MjModel, site_names, damping: float):
        self.mj_model = mj_model
        self.model = mjx.put_model(mj_model)
        self.site_ids = np.array([mj_model.site(n).id for n in site_names])
        self.site_bodies = mj_model.site_bodyid[self.site_ids]
        self.damping = float(damping)
        self.lower = jnp.asarray(mj_model.jnt_range[:, 0], jnp.float32)
        self.upper = jnp.asarray(mj_model.jnt_range[:, 1], jnp.float32)
        self._data = mjx.make_data(self.model)
        self.hand_dofs = _separate_chains(mj_model, self.site_bodies)
        # One trace of the arms' kinematics serves the IK step and the residual (each call after the
        # first reuses it, in tracing, vmap and lowering alike); XLA inlines the call.
        def arm_kinematics(qpos):
            return mjx.kinematics(self.model, self._data.replace(qpos=qpos))

        self._jit_kinematics = jax.jit(arm_kinematics)

    @property
    def nq(self) -> int:
        return self.mj_model.nq

    def _kinematics(self, qpos: jax.Array) -> mjx.Data:
        return mjx.com_pos(self.model, self._jit_kinematics(qpos))

    def hands(self, qpos: jax.Array) -> tuple[jax.Array, jax.Array]:
        """Hand poses: positions (n_hands, 3), rotations (n_hands, 3, 3)."""
        d = self._jit_kinematics(qpos)
        return d.site_xpos[self.site_ids], d.site_xmat[self.site_ids]

    def ik_step(
        self, qpos: jax.Array, target_pos: jax.Array, target_rot: jax.Array, split_hands: bool = True
    ) -> jax.Array:
        """One damped-least-squares step towards the targets.

        qpos: (nq,); target_pos: (n_hands, 3); target_rot: (n_hands, 3, 3).
        split_hands: one solve per hand when the hands' joint chains are separate (the same
        step as the full solve, cheaper); False always takes the full solve.
        """
        d = self._kinematics(qpos)
        pos = d.site_xpos[self.site_ids]  # (n_hands, 3)
        rot = d.site_xmat[self.site_ids]  # (n_hands, 3, 3)
        jacp, jacr = jax.vmap(lambda p, b: mjx.jac(self.model, d, p, b))(
            pos, self.site_bodies
        )  # each (n_hands, nv, 3)
        jac = jnp.concatenate([jacp, jacr], axis=-1)  # (n_hands, nv, 6)
        err = jnp.concatenate([target_pos - pos, rotation_error(rot, target_rot)], axis=-1)  # (n_hands, 6)
        if self.hand_dofs is None or not split_hands:
            dq = _dls(jnp.swapaxes(jac, 1, 2).reshape(-1, qpos.shape[0]), err.reshape(-1), self.damping)
        else:  # one small solve per hand, each over its own joints only
            hands = np.arange(len(self.site_ids))[:, None]
            own = jnp.swapaxes(jac[hands, self.hand_dofs], 1, 2)  # (n_hands, 6, k)
            dq_hands = jax.vmap(_dls, in_axes=(0, 0, None))(own, err, self.damping)  # (n_hands, k)
            dq = jnp.zeros_like(qpos).at[self.hand_dofs].set(dq_hands)
        return jnp.clip(qpos + dq, self.lower, self.upper)

    def residual(
        self, qpos: jax.Array, target_pos: jax.Array, target_rot: jax.Array
    ) -> tuple[jax.Array, jax.Array]:
        """Per-hand position error (m) and angle error (rad), each (n_hands,)."""
        pos, rot = self.hands(qpos)
        return (jnp.linalg.norm(target_pos - pos, axis=-1), rotation_angle(rot, target_rot))


def _dls(jac: jax.Array, err: jax.Array, damping: float) -> jax.Array:
    """J^T (J J^T + damping^2 I)^-1 e."""
    jjt = jac @ jac.T + damping**2 * jnp.eye(jac.shape[0])
    return jac.T @ jnp.linalg.solve(jjt, err)


def _separate_chains(mj_model: mujoco.MjModel, bodies) -> np.ndarray | None:
    """(n_hands, k) dof indices of the joints between the world and each hand's body, when
    the chains share no joint, have equal length and every joint is a hinge or slide (so
    dof and qpos indices agree); else None (the full solve)."""
    if mj_model.nq != mj_model.nv:
        return None
    chains = []
    for b in bodies:
        dofs = []
        while b > 0:
            dofs += range(mj_model.body_dofadr[b], mj_model.body_dofadr[b] + mj_model.body_dofnum[b])
            b = mj_model.body_parentid[b]
        chains.append(sorted(dofs))
    flat = [d for c in chains for d in c]
    if len(set(flat)) != len(flat) or len({len(c) for c in chains}) != 1:
        return None
    return np.asarray(chains, np.int32)


def solve_ik_numpy(
    mj_model: mujoco.MjModel,
    site_names,
    target_pos,
    target_rot,
    damping: float = 0.05,
    iterations: int = 300,
    qpos0=None,
) -> np.ndarray:
    """The same DLS iteration with MuJoCo's C Jacobians, to convergence.

    Used once at env construction for the start pose (so no JAX compile is paid
    for it) and as an independent reference in tests.
    """
    d = mujoco.MjData(mj_model)
    d.qpos[:] = 0.0 if qpos0 is None else qpos0
    ids = [mj_model.site(n).id for n in site_names]
    jp_ = np.zeros((3, mj_model.nv))
    jr_ = np.zeros((3, mj_model.nv))
    for _ in range(iterations):
        mujoco.mj_kinematics(mj_model, d)
        mujoco.mj_comPos(mj_model, d)
        rows, errs = [], []
        for i, s in enumerate(ids):
            mujoco.mj_jacSite(mj_model, d, jp_, jr_, s)
            rows += [jp_.copy(), jr_.copy()]
            rot = d.site_xmat[s].reshape(3, 3)
            errs += [
                target_pos[i] - d.site_xpos[s],
                0.5 * np.sum(np.cross(rot.T, np.asarray(target_rot[i]).T), axis=0),
            ]
        jac = np.concatenate(rows)
        err = np.concatenate(errs)
        dq = jac.T @ np.linalg.solve(jac @ jac.T + damping**2 * np.eye(len(err)), err)
        d.qpos[:] = np.clip(d.qpos + dq, mj_model.jnt_range[:, 0], mj_model.jnt_range[:, 1])
    return d.qpos.copy()
