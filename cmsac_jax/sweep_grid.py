"""Which keys a sweep may vary, and the grid of runs its axes make: config only (no jax), so
train.py refuses an axis that cannot be swept before anything heavy is imported. See sweep.py."""

from __future__ import annotations

import dataclasses
import itertools
from typing import Any, Mapping

from cmsac_jax import config as config_lib
from cmsac_jax.config import ConfigError

# Keys a sweep may vary: traced inside the training state, so one program serves every value.
SWEEPABLE = (
    "train.seed",
    "algo.actor_lr",
    "algo.critic_lr",
    "algo.alpha_lr",
    "algo.tau",
    "algo.init_alpha",
    "algo.gamma",
    "algo.constraint_reward",
    "algo.msac_weights",
    "algo.msac_bias",
)

# Keys whose values need programs of their own: grid points are grouped by them.
STRUCTURAL = ("algo.name",)

_STRUCTURE = "it changes the program's structure; sweep each value in its own config"
_WHY_NOT = {
    "train.updates_per_step": "it is the length of the update scan (a shape); run one sweep per value",
    "train.num_envs": "it sets the batch of env copies (a shape)",
    "train.buffer_capacity": "it sets the replay buffer's shape",
    "algo.batch_size": "it sets the update batch's shape",
    "algo.hidden_sizes": "it sets the networks' shapes",
    "algo.num_init_states": "it sets the constraint-estimate batch's shape",
    "algo.critic_update": _STRUCTURE,
    "algo.actor_critics": _STRUCTURE,
    "algo.violated_choice": _STRUCTURE,
    "algo.matmul_precision": _STRUCTURE,
    "algo.network_kernel": _STRUCTURE,
    "algo.critic_inputs": _STRUCTURE,
    "train.update_unroll": _STRUCTURE,
}


def check_sweep(cfg: config_lib.Config) -> None:
    """Refuses axes that are not traced, naming the key and why, before anything is compiled."""
    for key, values in cfg.sweep.axes.items():
        k = config_lib.axis_key(key)
        if k not in SWEEPABLE and k not in STRUCTURAL:
            why = _WHY_NOT.get(k) or (
                "environment parameters are compiled into the scene" if k.startswith("env.") else "it is not a config key that a sweep can trace")
            raise ConfigError(
                f"sweep.{key}: cannot be swept: {why}. Sweepable keys are: "
                + ", ".join("seed" if s == "train.seed" else s for s in SWEEPABLE)
                + "; and " + ", ".join(STRUCTURAL) + ", with one program per value"
            )
        if len(values) == 0:  # a value that is not a list is refused when the config is built
            raise ConfigError(f"sweep.{key}: expected a non-empty list of values, got {list(values)!r}")
        typed = config_lib.typed_axis(key, values)  # names the first value of the wrong type
        twice = [v for i, v in enumerate(typed) if v in typed[:i]]
        if twice:  # two identical runs would pass for two samples (a std of 0 over "two seeds")
            raise ConfigError(f"sweep.{key}: {twice[0]!r} is listed twice; list each value once")


def _replace(cfg: config_lib.Config, key: str, value: Any) -> config_lib.Config:
    section, field = key.split(".")
    raw = config_lib.to_dict(cfg)
    raw[section][field] = value
    raw["sweep"] = {"axes": {}}
    return config_lib.build(raw)


def grid(cfg: config_lib.Config) -> list[tuple[dict, config_lib.Config]]:
    """Every grid point as (settings, its own config without a sweep section), in axis order."""
    check_sweep(cfg)
    keys = list(cfg.sweep.axes)
    points = []
    for values in itertools.product(*(cfg.sweep.axes[k] for k in keys)):
        run_cfg = dataclasses.replace(cfg, sweep=config_lib.SweepConfig())
        for k, v in zip(keys, values):
            try:
                run_cfg = _replace(run_cfg, config_lib.axis_key(k), v)
            except ConfigError as e:  # a value out of range: named as the axis value it is
                raise ConfigError(f"sweep.{k}[{cfg.sweep.axes[k].index(v)}] = {v!r}: {e}") from None
        points.append((dict(zip(keys, values)), run_cfg))
    return points


def programs(cfg: config_lib.Config,
             points: list[tuple[dict, config_lib.Config]]) -> list[tuple[tuple, list[int], config_lib.Config]]:
    """The sweep's compiled programs, one per value of its STRUCTURAL keys: each as (those values,
    its grid points' indices, its base config: the sweep's, with the structural keys of its points)."""
    groups: dict[tuple, list[int]] = {}
    for i, (_, c) in enumerate(points):
        groups.setdefault(tuple(getattr(c.algo, k.split(".")[1]) for k in STRUCTURAL), []).append(i)
    out = []
    for values, idx in groups.items():
        first = points[idx[0]][1]
        out.append((values, idx, dataclasses.replace(cfg, algo=dataclasses.replace(cfg.algo, name=first.algo.name))))
    return out


def root_config(cfg: config_lib.Config, groups: list[tuple[tuple, list[int], config_lib.Config]]) -> config_lib.Config:
    """What the sweep's own folder holds as config.yaml (what --resume is checked against): its one
    program's base config, or the sweep's config when it runs several programs (`programs`)."""
    return groups[0][2] if len(groups) == 1 else cfg


def find_seed_axis(axes: Mapping[str, Any]) -> str | None:
    """The sweep axis that sets the seed (`seed` or `train.seed`), or None."""
    return next((a for a in axes if config_lib.axis_key(a) == "train.seed"), None)
