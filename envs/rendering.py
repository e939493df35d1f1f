"""Offscreen frames of the tray scene (arms, tray, ball, target).

Rendering uses the combined MjModel of ``envs/scene.py``: its qpos is the
physics qpos (tray, ball) followed by the 28 arm angles, and the target is a
mocap body. Needs an OpenGL backend: set ``MUJOCO_GL=egl`` (GPU or Mesa EGL)
before importing mujoco.
"""

from __future__ import annotations

from typing import Sequence

import mujoco
import numpy as np

from envs import scene


def _renderer(model: mujoco.MjModel, height: int, width: int):
    try:
        return mujoco.Renderer(model, height=height, width=width)
    except Exception as e:  # the GL backends raise a variety of types
        raise RuntimeError(
            "mujoco.Renderer could not create an OpenGL context. Install an EGL "
            "driver (e.g. `apt-get install libegl1 libgl1` or the GPU's EGL) and "
            "set MUJOCO_GL=egl before importing mujoco; osmesa also works "
            f"(`apt-get install libosmesa6`, MUJOCO_GL=osmesa). Cause: {e!r}"
        ) from e


def render_arrays(
    env,
    qpos: np.ndarray,
    arm_qpos: np.ndarray,
    target_pos: np.ndarray,
    height: int = 480,
    width: int = 640,
    camera: str = "overview",
) -> list[np.ndarray]:
    """Frames from arrays: qpos (n, 14), arm_qpos (n, 28), target_pos (n, 3)
    (world). Returns n uint8 arrays of shape (height, width, 3)."""
    model = mujoco.MjModel.from_xml_string(scene.combined_xml(env.scene_params))
    data = mujoco.MjData(model)
    nphys = env.mj_model.nq
    renderer = _renderer(model, height, width)
    frames = []
    try:
        for q, qa, tgt in zip(np.asarray(qpos), np.asarray(arm_qpos), np.asarray(target_pos)):
            data.qpos[:nphys] = q
            data.qpos[nphys:] = qa
            data.mocap_pos[0] = tgt
            mujoco.mj_kinematics(model, data)
            mujoco.mj_camlight(model, data)  # camera and light poses
            renderer.update_scene(data, camera=camera)
            frames.append(renderer.render().copy())
    finally:
        renderer.close()
    return frames


def render(
    env, states: Sequence, height: int = 480, width: int = 640, camera: str = "overview"
) -> list[np.ndarray]:
    """Frames of a list of single-copy env states (``brax.envs.base.State``)."""
    qpos = np.stack([np.asarray(s.pipeline_state.data.qpos) for s in states])
    arms = np.stack([np.asarray(s.pipeline_state.arm_qpos) for s in states])
    targets = np.stack([np.asarray(env.target_world(s.pipeline_state)) for s in states])
    return render_arrays(env, qpos, arms, targets, height, width, camera)
