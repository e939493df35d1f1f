"""The damped-least-squares arm IK: reaches, agrees with MuJoCo's C Jacobians,
and has finite, correct gradients."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from envs import ik, scene


@pytest.fixture(scope="module")
def arms():
    p = scene.SceneParams()
    model = mujoco.MjModel.from_xml_string(scene.arms_xml(p))
    return p, ik.ArmKinematics(model, scene.grip_site_names(), damping=0.05)


def tray_targets(p, pos, rot):
    """Hand targets of a tray at ``pos`` with rotation ``rot``."""
    anchors = pos + scene.anchor_local(p) @ rot.T
    return (jnp.asarray(anchors, jnp.float32), jnp.asarray(rot @ scene.anchor_local_rot(p), jnp.float32))


def rot_x(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


@pytest.fixture(scope="module")
def start_qpos(arms):
    p, a = arms
    tpos, trot = tray_targets(p, np.array([0, 0, p.start_height]), np.eye(3))
    return jnp.asarray(
        ik.solve_ik_numpy(a.mj_model, scene.grip_site_names(), np.asarray(tpos), np.asarray(trot)),
        jnp.float32,
    )


def test_ik_reaches_reachable_targets(arms, start_qpos):
    p, a = arms
    tpos, trot = tray_targets(p, np.array([0.03, -0.02, 1.03]), rot_x(0.1))
    solve = jax.jit(lambda q: jax.lax.fori_loop(0, 30, lambda _, q: a.ik_step(q, tpos, trot), q))
    q = solve(start_qpos)
    res_pos, res_rot = a.residual(q, tpos, trot)
    assert float(res_pos.max()) < 1e-3 and float(res_rot.max()) < 1e-2
    before, _ = a.residual(start_qpos, tpos, trot)
    assert float(before.max()) > 0.05


def test_ik_cannot_reach_anchors_below_the_limit(arms, start_qpos):
    # The paper's reason for the 0.85 m anchor limit: the hands can't follow.
    p, a = arms
    tpos, trot = tray_targets(p, np.array([0, 0, 0.80]), np.eye(3))
    q = jnp.asarray(
        ik.solve_ik_numpy(a.mj_model, scene.grip_site_names(), np.asarray(tpos), np.asarray(trot))
    )
    res_pos, _ = a.residual(q.astype(jnp.float32), tpos, trot)
    assert float(res_pos.min()) > 0.05


def test_ik_step_matches_the_mujoco_c_reference(arms, start_qpos):
    p, a = arms
    tpos, trot = tray_targets(p, np.array([0, 0.02, 1.0]), rot_x(-0.1))
    q_jax = a.ik_step(start_qpos, tpos, trot)
    q_ref = ik.solve_ik_numpy(
        a.mj_model,
        scene.grip_site_names(),
        np.asarray(tpos),
        np.asarray(trot),
        damping=0.05,
        iterations=1,
        qpos0=np.asarray(start_qpos),
    )
    np.testing.assert_allclose(q_jax, q_ref, atol=2e-4)


def test_per_hand_solves_equal_the_full_solve(arms, start_qpos):
    """Each hand moves only its own 7 joints, so the step splits into 6 x 6 solves exactly."""
    p, a = arms
    assert a.hand_dofs.shape == (4, 7) and len(set(a.hand_dofs.ravel())) == a.nq
    tpos, trot = tray_targets(p, np.array([0.03, -0.02, 1.02]), rot_x(0.15))
    split = a.ik_step(start_qpos, tpos, trot)
    full = a.ik_step(start_qpos, tpos, trot, split_hands=False)
    assert float(jnp.max(jnp.abs(split - start_qpos))) > 1e-3  # the step moves the arms
    np.testing.assert_allclose(split, full, atol=1e-5)


def test_ik_grad_is_finite_and_matches_finite_differences(arms, start_qpos):
    p, a = arms
    _, trot = tray_targets(p, np.zeros(3), rot_x(0.05))
    weights = jnp.asarray(np.random.default_rng(0).normal(size=a.nq), jnp.float32)

    def loss(height):
        tpos, _ = tray_targets(p, np.zeros(3), np.eye(3))
        tpos = tpos + jnp.array([0.0, 0.0, 1.0]) * height
        q = a.ik_step(a.ik_step(start_qpos, tpos, trot), tpos, trot)
        return jnp.dot(weights, q)

    h0, eps = 1.0, 1e-2
    grad = jax.jit(jax.grad(loss))(h0)
    jloss = jax.jit(loss)  # one compile instead of two eager passes through the kinematics
    fd = (jloss(h0 + eps) - jloss(h0 - eps)) / (2 * eps)
    assert np.isfinite(grad)
    assert float(grad) == pytest.approx(float(fd), rel=0.05, abs=1e-3)
    # And with respect to the joint angles themselves.
    tpos, _ = tray_targets(p, np.array([0, 0, 1.0]), np.eye(3))
    jq = jax.jit(jax.jacfwd(lambda q: a.ik_step(q, tpos, trot)))(start_qpos)
    assert np.all(np.isfinite(jq))


def test_rotation_error_is_angle_axis_for_small_angles():
    r = ik.rotation_error(jnp.eye(3), jnp.asarray(rot_x(0.01), jnp.float32))
    np.testing.assert_allclose(r, [0.01, 0, 0], atol=1e-6)
    angle = ik.rotation_angle(jnp.eye(3), jnp.asarray(rot_x(0.001), jnp.float32))
    assert float(angle) == pytest.approx(0.001, rel=1e-3)
