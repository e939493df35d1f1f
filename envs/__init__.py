"""MJX environments for cmsac-jax. The learner meets them only through
``make`` and the brax env contract (see docs/environment.md)."""

from __future__ import annotations

import dataclasses
import os

# XLA:CPU (jax 0.10.2, seen on a 2-core machine) at times deadlocks running MJX steps inside a
# lax.scan at batches of about 500 copies and more: every thread waits and the program never
# finishes (most tries at 500-1024 copies without this flag, none with it). The flag turns off the
# CPU backend's concurrency-optimized scheduler; it is read when the CPU backend starts, so it
# must be set before the first computation. GPU backends ignore it.
# A value of XLA_FLAGS that does not start with '-' is the path of a file of flags (XLA reads it
# so): that file is the user's, and is left as it is.
_CPU_FLAG = "--xla_cpu_enable_concurrency_optimized_scheduler=false"
_flags = os.environ.get("XLA_FLAGS", "").strip()
if "xla_cpu_enable_concurrency_optimized_scheduler" not in _flags and (not _flags or _flags.startswith("-")):
    os.environ["XLA_FLAGS"] = (_flags + " " + _CPU_FLAG).strip()

import importlib
from typing import TYPE_CHECKING, NamedTuple

from envs.tray_config import PHASE_NAMES, TrayBalanceConfig

TRAJECTORIES = ("ellipse", "s_curve", "square", "triangle")
# square and triangle measure generalization: evaluation only.
TRAINING_TRAJECTORIES = ("ellipse", "s_curve")


class _Entry(NamedTuple):
    """An env by name. Checking a config needs only `config` and `phases`, so train.py and
    evaluate.py refuse bad input without importing `module` (it loads mujoco, brax and jax)."""

    module: str  # where the env class lives, imported when an env is built
    cls: str
    config: type
    phases: tuple[str, ...]


_ENVS = {"tray_balance": _Entry("envs.tray_balance", "TrayBalance", TrayBalanceConfig, PHASE_NAMES)}
if TYPE_CHECKING:
    from envs.tray_balance import TrayBalance, TrayState
_LAZY = ("TrayBalance", "TrayState")  # names of envs.tray_balance, loaded on first use


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_ENVS["tray_balance"].module), name)
    raise AttributeError(f"module 'envs' has no attribute {name!r}")


def _lookup(name: str):
    if name not in _ENVS:
        raise ValueError(f"unknown env {name!r}; choose one of {tuple(_ENVS)}")
    return _ENVS[name]


def phase_names(name: str) -> tuple[str, ...]:
    """What each of the env's phases is, by index (tray_balance: lift, target)."""
    return tuple(_lookup(name).phases)


def config_class(name: str) -> type:
    """The frozen dataclass of every parameter ``make(name, ...)`` accepts."""
    return _lookup(name).config


def make(name: str, trajectory: str | tuple[str, ...] = "ellipse", **overrides) -> TrayBalance:
    """Builds an env; ``overrides`` are fields of ``config_class(name)``. ``trajectory`` is one
    path family, or a tuple of them (each episode follows one; see ``TrayBalance``)."""
    entry = _lookup(name)
    cfg_cls = entry.config
    names = (trajectory,) if isinstance(trajectory, str) else tuple(trajectory)
    bad = [t for t in names if t not in TRAJECTORIES]
    if bad or not names:
        raise ValueError(f"unknown trajectory {', '.join(map(repr, bad)) or '(none given)'}; choose one of {TRAJECTORIES}")
    allowed = [f.name for f in dataclasses.fields(cfg_cls)]
    for key in overrides:
        if key not in allowed:
            raise ValueError(f"unknown {name} parameter {key!r}; allowed: {', '.join(allowed)}")
    return getattr(importlib.import_module(entry.module), entry.cls)(trajectory, cfg_cls(**overrides))


def from_config(env_config, trajectory: str | tuple[str, ...] | None = None) -> TrayBalance:
    """Builds the env a run config's `env` section names (`name`, `trajectory`, `params`);
    `trajectory` overrides the section's path (evaluation on unseen paths)."""
    return make(env_config.name, trajectory=trajectory or env_config.trajectory, **dict(env_config.params))


__all__ = [
    "make",
    "from_config",
    "config_class",
    "TRAJECTORIES",
    "TRAINING_TRAJECTORIES",
    "TrayBalance",
    "TrayBalanceConfig",
    "TrayState",
]
