"""Hyperparameter and seed sweeps as one vmapped program."""

from __future__ import annotations

from cmsac_jax.config import ConfigError


def check_sweep(cfg) -> None:
    raise ConfigError("sweep: sweeps are not available yet in this version")
