"""cmsac-jax: C-MSAC and MSAC learners in JAX. Knows only the env contract (see `toy.py`).

The names below load on first use: `import cmsac_jax.config` (what train.py and evaluate.py
check input with) stays free of jax, so bad input is refused in a fraction of a second.
"""

import importlib

_HOMES = {
    "RolloutResult": "acting", "rollout": "acting",
    "Hyperparams": "hyperparams",
    "Networks": "networks", "join_agents": "networks", "split_agents": "networks",
    "constraint_threshold": "phases", "estimate_returns": "phases", "select_phase": "phases",
    "LearnerState": "training", "Trainer": "training", "TrainState": "training", "make_trainer": "training",
}

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name in _HOMES:
        return getattr(importlib.import_module(f"cmsac_jax.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'cmsac_jax' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_HOMES))
