"""MJCF for the tray-balancing scene.

Three models are built from one description so that they agree exactly:

* the physics model: floor, free tray (with its four anchor sites) and free
  ball. This is the only model MJX steps, so the arms can never push the tray or
  enter the contact solver;
* the arms model: two humanoid upper bodies fixed to the world, whose 28 hinge
  angles are driven by the IK in ``envs/ik.py`` (every geom has contype = 0 and
  conaffinity = 0);
* the combined model, used only for rendering: physics bodies first (same qpos
  layout), then the arms, then a mocap target marker and a fixed camera.
"""

from __future__ import annotations

import dataclasses

import numpy as np

# Anchor order: agent 0 holds anchors 0, 1 (the -x side), agent 1 holds 2, 3.
ANCHOR_SIGNS = np.array([[-1, -1], [-1, 1], [1, -1], [1, 1]], np.float64)
ARM_JOINTS = ("sh_pitch", "sh_roll", "sh_yaw", "elbow", "wr_pitch", "wr_roll", "wr_yaw")


@dataclasses.dataclass(frozen=True)
class SceneParams:
    tray_half: float = 0.4  # half side length of the square tray (m)
    tray_half_thickness: float = 0.01
    tray_mass: float = 5.5  # kg
    ball_radius: float = 0.03  # m
    ball_mass: float = 0.1  # kg
    start_height: float = 0.95  # tray centre at reset (m)
    physics_dt: float = 0.004  # s
    solver_iterations: int = 2
    ls_iterations: int = 4
    # Humanoids stand this far from the tray centre, facing it.
    body_distance: float = 0.7
    shoulder_height: float = 1.35
    shoulder_half_width: float = 0.2
    upper_arm: float = 0.28
    forearm: float = 0.26
    hand: float = 0.06


def anchor_local(p: SceneParams) -> np.ndarray:
    """(4, 3) anchor positions in the tray frame (the tray's corners)."""
    xy = ANCHOR_SIGNS * p.tray_half
    return np.concatenate([xy, np.zeros((4, 1))], axis=1)


def anchor_local_rot(p: SceneParams) -> np.ndarray:
    """(4, 3, 3) hand orientation each anchor asks for, in the tray frame.

    The hand's fingers (its site's -z) point horizontally at the tray's centre
    line, palm down: a rotation of -90 degrees about the agent's y axis, with the
    agent's frame yawed by 180 degrees on the +x side.
    """
    ry = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    rz = np.diag([-1.0, -1.0, 1.0])
    return np.stack([ry, ry, rz @ ry, rz @ ry])


def _fmt(v) -> str:
    return " ".join(f"{float(x):.6g}" for x in np.ravel(v))


def _physics_bodies(p: SceneParams) -> str:
    h, t, r = p.tray_half, p.tray_half_thickness, p.ball_radius
    sites = "\n".join(
        f'      <site name="anchor{i}" pos="{_fmt(a)}" size="0.015" rgba="1 0.5 0 1"/>'
        for i, a in enumerate(anchor_local(p))
    )
    ball_z = p.start_height + t + r
    return f"""
    <body name="tray" pos="0 0 {p.start_height}">
      <freejoint name="tray"/>
      <geom name="tray" type="box" size="{h} {h} {t}" mass="{p.tray_mass}"
            rgba="0.55 0.4 0.25 1"/>
{sites}
    </body>
    <body name="ball" pos="0 0 {ball_z}">
      <freejoint name="ball"/>
      <geom name="ball" type="sphere" size="{r}" mass="{p.ball_mass}"
            rgba="0.9 0.1 0.1 1"/>
    </body>"""


def _humanoid(p: SceneParams, agent: int) -> str:
    """One upper body, fixed to the world, facing the tray along its local +x."""
    x = -p.body_distance if agent == 0 else p.body_distance
    yaw = 0.0 if agent == 0 else np.pi
    vis = 'contype="0" conaffinity="0" group="1"'
    arms = []
    for side, y in (("r", -p.shoulder_half_width), ("l", p.shoulder_half_width)):
        n = f"a{agent}{side}"
        arms.append(f"""
      <body name="{n}_upper" pos="0 {y} {p.shoulder_height}">
        <joint name="{n}_sh_pitch" axis="0 1 0" range="-3.0 1.0"/>
        <joint name="{n}_sh_roll" axis="1 0 0" range="-1.6 1.6"/>
        <joint name="{n}_sh_yaw" axis="0 0 1" range="-1.6 1.6"/>
        <geom type="capsule" fromto="0 0 0 0 0 {-p.upper_arm}" size="0.04" {vis}
              rgba="0.3 0.5 0.8 1"/>
        <body name="{n}_fore" pos="0 0 {-p.upper_arm}">
          <joint name="{n}_elbow" axis="0 1 0" range="-2.6 0.05"/>
          <geom type="capsule" fromto="0 0 0 0 0 {-p.forearm}" size="0.035" {vis}
                rgba="0.3 0.5 0.8 1"/>
          <body name="{n}_hand" pos="0 0 {-p.forearm}">
            <joint name="{n}_wr_pitch" axis="0 1 0" range="-1.8 1.8"/>
            <joint name="{n}_wr_roll" axis="1 0 0" range="-1.6 1.6"/>
            <joint name="{n}_wr_yaw" axis="0 0 1" range="-1.8 1.8"/>
            <geom type="box" pos="0 0 {-p.hand / 2}" size="0.02 0.04 {p.hand / 2}"
                  {vis} rgba="0.9 0.75 0.6 1"/>
            <site name="{n}_grip" pos="0 0 {-p.hand}" size="0.012"/>
          </body>
        </body>
      </body>""")
    sh = p.shoulder_height
    return f"""
    <body name="human{agent}" pos="{x} 0 0" euler="0 0 {yaw:.9f}">
      <geom type="capsule" fromto="0 -0.09 0.05 0 -0.09 0.9" size="0.06" {vis}
            rgba="0.25 0.25 0.3 1"/>
      <geom type="capsule" fromto="0 0.09 0.05 0 0.09 0.9" size="0.06" {vis}
            rgba="0.25 0.25 0.3 1"/>
      <geom type="capsule" fromto="0 0 0.95 0 0 {sh - 0.05}" size="0.14" {vis}
            rgba="0.3 0.5 0.8 1"/>
      <geom type="capsule" fromto="0 {-p.shoulder_half_width} {sh} 0 {p.shoulder_half_width} {sh}"
            size="0.05" {vis} rgba="0.3 0.5 0.8 1"/>
      <geom type="sphere" pos="0 0 {sh + 0.2}" size="0.11" {vis}
            rgba="0.9 0.75 0.6 1"/>
{"".join(arms)}
    </body>"""


def grip_site_names() -> tuple[str, ...]:
    """Hand sites in anchor order (agent 0 right/left, agent 1 right/left).

    Agent 1 is yawed by 180 degrees, so its right hand ("r", local -y) is at world
    +y; anchors 2 and 3 are at world -y and +y, hence the l, r order there.
    """
    return ("a0r_grip", "a0l_grip", "a1l_grip", "a1r_grip")


def _option(p: SceneParams) -> str:
    return (
        '<compiler angle="radian"/>\n  '
        f'<option timestep="{p.physics_dt}" iterations="{p.solver_iterations}"'
        f' ls_iterations="{p.ls_iterations}"/>'
    )


def physics_xml(p: SceneParams) -> str:
    return f"""<mujoco model="tray_balance_physics">
  {_option(p)}
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.8 0.8 0.8 1"/>
{_physics_bodies(p)}
  </worldbody>
</mujoco>"""


def arms_xml(p: SceneParams) -> str:
    return f"""<mujoco model="tray_balance_arms">
  <compiler angle="radian"/>
  <worldbody>
{_humanoid(p, 0)}
{_humanoid(p, 1)}
  </worldbody>
</mujoco>"""


def combined_xml(p: SceneParams) -> str:
    return f"""<mujoco model="tray_balance">
  {_option(p)}
  <visual><global offwidth="1280" offheight="960"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.75 0.75 0.75"
             rgb2="0.6 0.6 0.6" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 -1 4" dir="0 0.25 -1" directional="true"/>
    <camera name="overview" pos="0 -2.9 2.3" xyaxes="1 0 0 0 0.45 0.893"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid"/>
{_physics_bodies(p)}
{_humanoid(p, 0)}
{_humanoid(p, 1)}
    <body name="target" mocap="true">
      <geom type="sphere" size="{p.ball_radius * 0.6}" contype="0" conaffinity="0"
            rgba="0.1 0.9 0.2 0.8"/>
    </body>
  </worldbody>
</mujoco>"""
