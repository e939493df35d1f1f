"""The tray env's parameters, apart from its simulator: train.py and evaluate.py check a config
against them before mujoco, brax or jax are imported."""

from __future__ import annotations

import dataclasses

from envs import scene

PHASE_NAMES = ("lift", "target")  # what each phase index is (TrayBalance.phase_names)


@dataclasses.dataclass(frozen=True)
class TrayBalanceConfig:
    """Every parameter ``envs.make("tray_balance", **overrides)`` accepts."""

    episode_length: int = 500  # T, control steps
    action_scale: float = 100.0  # N per unit action
    n_substeps: int = 5  # physics steps per control step (50 Hz)
    physics_dt: float = 0.004  # s
    solver_iterations: int = 2  # 2 / 4: within 0.05 mm of a converged solve (docs/environment.md)
    ls_iterations: int = 4
    tray_mass: float = 5.5  # kg: with the ball, 13.7 N per anchor, 13.7% of range
    tray_half: float = 0.4  # m: the tray is 0.8 x 0.8
    tray_half_thickness: float = 0.01  # m: 0.02 thick
    ball_radius: float = 0.03  # m
    ball_mass: float = 0.1  # kg
    start_height: float = 0.95  # m, tray centre at reset
    lift_height: float = 0.10  # m: p0 = start + lift_height
    ball_start_noise: float = 0.02  # m, uniform offset of the ball in x, y
    ellipse_axis_min: float = 0.1  # m
    ellipse_axis_max: float = 0.3  # m
    # Rewards (paper sec. 5.2, 6.2).
    lift_dist_weight: float = 0.8
    lift_ang_weight: float = 0.2
    dist_scale: float = 5.0
    ang_scale: float = 20.0
    target_scale: float = 25.0
    msac_lift_weight: float = 0.85
    msac_target_weight: float = 0.16
    msac_time_weight: float = 0.1
    on_target_threshold: float = 0.95  # on_target = r_target > this
    # Termination (paper sec. 5.3).
    edge_margin: float = 0.03  # m: ball centre this close to the rim
    ball_escape_height: float = 0.3  # m above the ball's resting height
    ground_tolerance: float = 0.02  # m above the floor counts as on it
    anchor_min_height: float = 0.85  # m
    # Arms.
    ik_damping: float = 0.05  # lambda of the DLS step
    ik_iterations: int = 2  # DLS steps per control step
    # Evaluation-time disturbance (paper sec. 6.3.5); 0 = off.
    disturbance_scale: float = 0.0  # std of the kick, in action units
    disturbance_interval: int = 10  # control steps between kicks
    obs_clip: float = 10.0

    def __post_init__(self):
        positive = (
            "episode_length",
            "action_scale",
            "n_substeps",
            "physics_dt",
            "solver_iterations",
            "ls_iterations",
            "tray_mass",
            "tray_half",
            "tray_half_thickness",
            "ball_radius",
            "ball_mass",
            "start_height",
            "disturbance_interval",
            "obs_clip",
            "ik_damping",
        )
        for k in positive:
            if not getattr(self, k) > 0:
                raise ValueError(f"{k} must be > 0, got {getattr(self, k)!r}")
        for k in ("ik_iterations", "disturbance_scale", "ball_start_noise", "edge_margin"):
            if getattr(self, k) < 0:
                raise ValueError(f"{k} must be >= 0, got {getattr(self, k)!r}")
        if not 0 < self.ellipse_axis_min <= self.ellipse_axis_max:
            raise ValueError(
                "need 0 < ellipse_axis_min <= ellipse_axis_max, got "
                f"{self.ellipse_axis_min}, {self.ellipse_axis_max}"
            )
        safe = self.tray_half - 2 * self.ball_radius
        if self.ellipse_axis_max > safe:
            raise ValueError(
                f"ellipse_axis_max {self.ellipse_axis_max} leaves less "
                f"than two ball radii to the edge (max {safe:.3f})"
            )

    def scene_params(self) -> scene.SceneParams:
        """The scene's share of this config: the SceneParams fields this config also has, by name
        (the humanoids' proportions keep SceneParams' defaults)."""
        shared = {f.name for f in dataclasses.fields(scene.SceneParams)} & {f.name for f in dataclasses.fields(self)}
        return scene.SceneParams(**{k: getattr(self, k) for k in shared})
