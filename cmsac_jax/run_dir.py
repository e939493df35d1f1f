"""Run folders and the checks train.py makes before it builds anything: whether a folder may be
written or resumed, whether a resume changes what it may not, and how whole chunks round the
run's length. Only the config reader is imported here (no jax), so a refusal comes at once."""

from __future__ import annotations

import math
import os
import re
from typing import Any, Mapping

from cmsac_jax import config as config_lib


class RunError(RuntimeError):
    """A run folder cannot be used as asked (exists, missing, not a run)."""


class CheckpointError(RuntimeError):
    """A run's checkpoint cannot be restored (damaged, or of other shapes than the config's)."""


# A run's best actor (train.keep_best), beside checkpoints/.
BEST_DIR = "best"

# What a resumed run may change: how long it trains, where it runs, when Python evaluates (and
# on which paths besides the training one) and when it checkpoints. Everything else (the learner,
# its hyperparameters, the env, the sweep's axes) comes back from the checkpoint, so a resume that
# changed it would train on with the old values while its config.yaml said otherwise.
RESUME_MAY_CHANGE = (
    "train.total_env_steps", "train.devices", "train.run_devices", "train.eval_every",
    "train.eval_episodes", "train.eval_trajectories", "train.checkpoint_every", "train.keep_checkpoints",
    "train.keep_best",
)


def _flatten(tree: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(tree, Mapping) and tree:
        return {k: v for key, sub in tree.items() for k, v in _flatten(sub, f"{prefix}{key}.").items()}
    return {prefix[:-1]: tree}


def check_resume_config(out: str, cfg: config_lib.Config) -> None:
    """Refuses to resume the run in `out` with a config that differs from its own config.yaml
    in anything but RESUME_MAY_CHANGE, naming every such key with both values."""
    path = os.path.join(out, "config.yaml")
    try:  # through the typed config, so that keys added since the run was written read as their defaults
        saved = _flatten(config_lib.to_dict(config_lib.load(path)))
    except config_lib.ConfigError as e:
        raise RunError(f"--resume: the run's own {path} does not load ({e}); restore it, or train a new run "
                       f"with another --out") from None
    wanted = _flatten(config_lib.to_dict(cfg))
    unset = "(unset)"
    changed = [k for k in sorted(set(saved) | set(wanted))
               if k not in RESUME_MAY_CHANGE and saved.get(k, unset) != wanted.get(k, unset)]
    # an emptied section ({} on one side) is named by the keys it lost, not once more as a whole
    changed = [k for k in changed if not any(c.startswith(k + ".") for c in changed)]
    axes = {config_lib.axis_key(k[len("sweep.axes."):]) for k in saved if k.startswith("sweep.axes.")}
    if changed:
        shown = lambda k: "sweep." + k[len("sweep.axes."):] if k.startswith("sweep.axes.") else k  # as --set names it
        lines = "; ".join(f"{shown(k)} is {wanted.get(k, unset)!r} here but {saved.get(k, unset)!r} in the run"
                          + (" (a sweep axis there: each run has its own value, from sweep.axes)" if k in axes else "")
                          for k in changed)
        raise RunError(
            f"--resume: {lines} ({path}). A resumed run goes on with its own learner, env and sweep, so "
            f"this would not take effect; only {', '.join(RESUME_MAY_CHANGE)} may change on --resume. "
            f"Drop those --set/--config values, or train a new run with another --out")


def write_whole(path: str, text: str) -> None:
    """Writes a file whole or not at all: a kill mid-write leaves the previous version (or none)."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def steps_per_chunk(cfg: config_lib.Config) -> int:
    return cfg.train.chunk_iterations * cfg.train.num_envs


def num_chunks(cfg: config_lib.Config) -> int:
    return max(1, math.ceil(cfg.train.total_env_steps / steps_per_chunk(cfg)))


def length_note(cfg: config_lib.Config) -> str | None:
    """A note when whole chunks make the run more than 10% longer than train.total_env_steps
    (at the shipped configs the rounding is under 1%, and goes unsaid)."""
    trained = num_chunks(cfg) * steps_per_chunk(cfg)
    if trained <= 1.1 * cfg.train.total_env_steps:
        return None
    return (f"note: train.total_env_steps={cfg.train.total_env_steps} rounds up to whole chunks of "
            f"train.chunk_iterations x train.num_envs = {steps_per_chunk(cfg)} env steps: this trains {trained}")


def sweep_of(folder: str) -> str | None:
    """The sweep folder that `folder` is a run-NNN/ (or a program-<algo>/) of, or None."""
    parent = os.path.dirname(os.path.normpath(folder))
    if not re.fullmatch(r"run-\d+|program-.+", os.path.basename(os.path.normpath(folder))):
        return None
    try:  # the config reader's own YAML rules, `sweep: {seed: [...]}` shorthand included
        raw = config_lib.load_raw(os.path.join(parent, "config.yaml"))
    except (config_lib.ConfigError, OSError):
        return None
    sweep = raw.get("sweep")
    return parent if isinstance(sweep, Mapping) and sweep.get("axes") else None


def check_not_sweep_part(out: str) -> None:
    """Refuses to resume a sweep's run-NNN/ or program-<algo>/ folder on its own: the sweep
    keeps the training state of all its runs."""
    sweep = sweep_of(out)
    if sweep is not None:
        raise RunError(f"--resume: {out} is part of the sweep {sweep}, which keeps the training state of all its "
                       f"runs; resume the whole sweep: python train.py --out {sweep} --resume")


def _is_run(folder: str) -> bool:
    """Whether `folder` is a run's or a sweep's: this project's config.yaml (its env, algo and
    train sections) beside what training writes (metrics.jsonl, summary.json, checkpoints/,
    best/, a sweep's run-NNN/ or program-<algo>/). An input config kept in a folder of runs, or
    another tool's config.yaml and checkpoints/, is neither."""
    try:
        names = os.listdir(folder)
    except OSError:
        return False
    if "config.yaml" not in names or not any(
            n in ("metrics.jsonl", "summary.json", "checkpoints", "best") or re.fullmatch(r"run-\d+|program-.+", n)
            for n in names):
        return False
    try:
        raw = config_lib.load_raw(os.path.join(folder, "config.yaml"))
    except (config_lib.ConfigError, OSError):
        return False
    return isinstance(raw, Mapping) and {"env", "algo", "train"} <= set(raw)


def check_outside_runs(out: str) -> None:
    """Refuses a new run's folder inside another run's or sweep's (`_is_run`), the path as written
    or as the links in it resolve: among that run's checkpoints/, best/ or a sweep's run-NNN/, it
    would be taken for one of them, or pruned with them."""
    for path in dict.fromkeys((os.path.abspath(out), os.path.realpath(out))):
        parent = os.path.dirname(path)
        while parent != path:
            if _is_run(parent):
                raise RunError(f"--out {out} lies inside the run folder {parent}, among that run's own files "
                               "(checkpoints/, best/, a sweep's run-NNN/), which would be taken for it or pruned "
                               "with it; choose a folder outside it with --out")
            path, parent = parent, os.path.dirname(parent)


def uncreatable(out: str) -> str | None:
    """Why the folder `out` (not there yet) cannot be made, or None: its nearest existing parent
    is a file, or a folder this user cannot write in."""
    parent = os.path.dirname(os.path.abspath(out))
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        return f"{parent} is a file, so no folder can be made under it"
    if not os.access(parent, os.W_OK | os.X_OK):
        return f"{parent} is not writable here"
    return None


def prepare_run_dir(out: str, resume: bool) -> None:
    """Refuses to reuse a folder unless resuming (an empty one holds nothing to lose); refuses
    to resume what is not a run."""
    if resume:
        if not os.path.exists(out):
            raise RunError(f"--resume: {out} does not exist; drop --resume to start a new run there")
        if not os.path.isdir(out):
            raise RunError(f"--resume: {out} is a file, not a run folder; point --out at a folder made by train.py")
        if not os.path.isfile(os.path.join(out, "config.yaml")):
            raise RunError(f"--resume: {out} is not a run folder (it has no config.yaml)")
        return
    if os.path.exists(out) and not os.path.isdir(out):
        raise RunError(f"--out {out} is a file; choose a folder with --out")
    problem = uncreatable(out)
    if problem:
        raise RunError(f"--out {out}: {problem}; choose another folder with --out")
    # what a kill left while a new run wrote its first file (write_whole) holds nothing to lose
    if os.path.isdir(out) and set(os.listdir(out)) - {"config.yaml.tmp"}:
        sweep = sweep_of(out)
        if sweep is not None:  # a sweep's run resumes only with its sweep
            fix = f"it is part of the sweep {sweep} (continue it with --out {sweep} --resume), or choose another folder with --out"
        elif os.path.isfile(os.path.join(out, "config.yaml")):
            fix = "pass --resume to continue that run, or choose another folder with --out"
        else:
            fix = "choose another folder with --out"
        raise RunError(f"{out} already exists and is never overwritten: {fix}")
