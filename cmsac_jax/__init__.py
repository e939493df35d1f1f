"""cmsac-jax: C-MSAC and MSAC learners in JAX. Knows only the env contract (see `toy.py`)."""

from cmsac_jax.acting import RolloutResult, rollout
from cmsac_jax.hyperparams import Hyperparams
from cmsac_jax.networks import Networks, join_agents, split_agents
from cmsac_jax.phases import constraint_threshold, estimate_returns, select_phase
from cmsac_jax.training import LearnerState, Trainer, TrainState, make_trainer

__all__ = [
    "Hyperparams", "LearnerState", "Networks", "RolloutResult", "TrainState", "Trainer",
    "constraint_threshold", "estimate_returns", "join_agents", "make_trainer", "rollout",
    "select_phase", "split_agents",
]
