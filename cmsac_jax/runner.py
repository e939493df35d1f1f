"""The host side of training: run folders, the chunk loop, logging, evaluation and checkpoints.

Python only wakes up between compiled chunks (`trainer.run_chunk`). Everything a resumed run
needs lives in the checkpointed TrainState, and evaluation keys derive from (seed, env_steps),
so a run resumed from any checkpoint writes the same metrics lines as one that never stopped.
Only the wall-clock fields (`wall_s`, `env_steps_per_s`) differ between such runs.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from typing import Any, Callable, Mapping

import jax
import jax.numpy as jnp
import numpy as np

from cmsac_jax import config as config_lib
from cmsac_jax.checkpoint import Checkpointer, CheckpointError

WALL_CLOCK_KEYS = ("wall_s", "env_steps_per_s")


class RunError(RuntimeError):
    """A run folder cannot be used as asked (exists, missing, not a run)."""


def _to_python(x: Any) -> Any:
    x = np.asarray(x)
    if x.ndim == 0:
        v = x.item()
        if isinstance(v, float) and not math.isfinite(v):
            return None
        return v
    return [_to_python(v) for v in x]


def steps_per_chunk(cfg: config_lib.Config) -> int:
    return cfg.train.chunk_iterations * cfg.train.num_envs


def num_chunks(cfg: config_lib.Config) -> int:
    return max(1, math.ceil(cfg.train.total_env_steps / steps_per_chunk(cfg)))


def _crossed(prev_steps: int, steps: int, every: int) -> bool:
    return steps // every > prev_steps // every


def prepare_run_dir(out: str, resume: bool) -> None:
    """Refuses to reuse a folder unless resuming; refuses to resume what is not a run."""
    if resume:
        if not os.path.isdir(out):
            raise RunError(f"--resume: {out} does not exist; drop --resume to start a new run there")
        if not os.path.isfile(os.path.join(out, "config.yaml")):
            raise RunError(f"--resume: {out} is not a run folder (it has no config.yaml)")
        return
    if os.path.exists(out):
        raise RunError(
            f"{out} already exists and is never overwritten: pass --resume to continue that run, "
            "or choose another folder with --out"
        )


def read_metrics(path: str) -> list[dict]:
    if not os.path.exists(path):
        return []
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line:
                try:
                    rows.append(json.loads(line))
                except json.JSONDecodeError:
                    break  # a line cut by a kill: everything after it is regenerated
    return rows


def _rewrite_metrics(path: str, rows: list[dict]) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    os.replace(tmp, path)


class _Progress:
    """A one-line progress bar on stderr with env steps/s and ETA (no dependency beyond tqdm)."""

    def __init__(self, total: int, initial: int, enabled: bool):
        self.enabled = enabled
        self._bar = None
        if enabled:
            from tqdm import tqdm

            self._bar = tqdm(total=total, initial=initial, unit="step", unit_scale=True, dynamic_ncols=True,
                             file=sys.stderr, smoothing=0.3)

    def update(self, n: int, postfix: dict) -> None:
        if self._bar is not None:
            self._bar.set_postfix(postfix, refresh=False)
            self._bar.update(n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


@dataclasses.dataclass
class RunResult:
    out: str
    rows: list[dict]
    summary: dict
    state: Any


def train_run(
    cfg: config_lib.Config,
    env: Any,
    out: str,
    make_trainer: Callable,
    hyperparams_from_config: Callable,
    resume: bool = False,
    aliases: Mapping[str, str] | None = None,
    progress: bool = True,
    plot: bool = True,
) -> RunResult:
    """Trains one run into `out` (a new folder, or an existing run with resume=True).

    aliases: extra metric names for the report, {new_name: existing_eval_key}, e.g.
    {"eval/target_reward": "eval/r_target"}; the learner itself knows nothing of them.
    """
    aliases = dict(aliases or {})
    prepare_run_dir(out, resume)
    os.makedirs(out, exist_ok=True)
    cfg_path = os.path.join(out, "config.yaml")
    metrics_path = os.path.join(out, "metrics.jsonl")

    trainer = make_trainer(cfg, env)
    hp = hyperparams_from_config(cfg.algo)
    seed_key = jax.random.PRNGKey(cfg.train.seed)
    init_key, eval_root = jax.random.split(seed_key)

    ckpt = Checkpointer(os.path.join(out, "checkpoints"), max_to_keep=cfg.train.keep_checkpoints)
    abstract = jax.eval_shape(trainer.init, init_key, hp)
    state, start_chunk, wall_offset, rows = None, 0, 0.0, []
    if resume:
        restored = ckpt.restore_latest(abstract)
        if restored is not None:
            state, meta = restored
            start_chunk = int(meta["chunk"])
            wall_offset = float(meta.get("wall_s", 0.0))
            rows = [r for r in read_metrics(metrics_path) if r["env_steps"] <= int(meta["step"])]
            _rewrite_metrics(metrics_path, rows)
            print(f"resuming {out} from env step {meta['step']}", file=sys.stderr)
    with open(cfg_path, "w") as f:
        f.write(config_lib.dump(cfg))
    if state is None:
        state = trainer.init(init_key, hp)
        rows = []
        _rewrite_metrics(metrics_path, rows)

    evaluate = jax.jit(trainer.evaluate)
    chunk_steps = steps_per_chunk(cfg)
    n_chunks = num_chunks(cfg)
    total_steps = n_chunks * chunk_steps

    def run_eval(state, env_steps: int) -> dict:
        key = jax.random.fold_in(eval_root, env_steps)
        ev = {k: _to_python(v) for k, v in jax.device_get(evaluate(state, key)).items()}
        for new, old in aliases.items():
            if old in ev:
                ev[new] = ev[old]
        return ev

    last_eval = rows[-1] if rows else None
    latest_eval = {k: v for k, v in (last_eval or {}).items() if k.startswith("eval/")}
    if start_chunk == 0 and not rows:
        latest_eval = run_eval(state, 0)
        rows.append({"env_steps": 0, "episodes": 0, "wall_s": 0.0, "env_steps_per_s": 0.0, **latest_eval})
        _append(metrics_path, rows[-1])
    episodes = int(rows[-1].get("episodes", 0)) if rows else 0

    bar = _Progress(total_steps, start_chunk * chunk_steps, progress)
    t_start = time.time()
    try:
        for chunk in range(start_chunk, n_chunks):
            t0 = time.time()
            state, m = trainer.run_chunk(state)
            m = {k: _to_python(v) for k, v in jax.device_get(m).items()}
            dt = time.time() - t0
            env_steps = (chunk + 1) * chunk_steps
            prev = chunk * chunk_steps
            episodes += int(m.pop("train/episodes", 0) or 0)
            m.pop("env_steps", None)
            if _crossed(prev, env_steps, cfg.train.eval_every) or chunk == n_chunks - 1:
                latest_eval = run_eval(state, env_steps)
            row = {
                "env_steps": env_steps,
                "episodes": episodes,
                "wall_s": wall_offset + time.time() - t_start,
                "env_steps_per_s": chunk_steps / max(dt, 1e-9),
                **m,
                **latest_eval,
            }
            rows.append(row)
            _append(metrics_path, row)
            if _crossed(prev, env_steps, cfg.train.checkpoint_every) or chunk == n_chunks - 1:
                ckpt.save(env_steps, state, trainer.actor_params(state),
                          {"chunk": chunk + 1, "wall_s": row["wall_s"]})
            bar.update(chunk_steps, _postfix(row))
    finally:
        bar.close()
        ckpt.close()

    summary = _summary(cfg, rows)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    if plot:
        plot_learning_curves({os.path.basename(out.rstrip("/")): rows}, os.path.join(out, "learning_curve.png"))
    return RunResult(out=out, rows=rows, summary=summary, state=state)


def _append(path: str, row: dict) -> None:
    with open(path, "a") as f:
        f.write(json.dumps(row) + "\n")
        f.flush()
        os.fsync(f.fileno())


def _postfix(row: dict) -> dict:
    out = {"steps/s": f"{row['env_steps_per_s']:.3g}"}
    for k, v in row.items():
        if k.startswith("J/") and v is not None:
            out[k] = f"{v:.3g}"
    if row.get("eval/return_phase0") is not None:
        out["eval/r0"] = f"{row['eval/return_phase0']:.3f}"
    return out


def _summary(cfg: config_lib.Config, rows: list[dict]) -> dict:
    last = rows[-1]
    timed = [r for r in rows if r.get("env_steps_per_s")]
    return {
        "algo": cfg.algo.name,
        "trajectory": cfg.env.trajectory,
        "seed": cfg.train.seed,
        "env_steps": last["env_steps"],
        "episodes": last.get("episodes", 0),
        "wall_s": last["wall_s"],
        "mean_env_steps_per_s": float(np.mean([r["env_steps_per_s"] for r in timed])) if timed else None,
        "final": {k: v for k, v in last.items() if k.startswith(("eval/", "J/", "threshold/", "phase_fraction/"))},
    }


def plot_learning_curves(runs: Mapping[str, list[dict]], path: str) -> None:
    """Eval returns per phase, constraint estimates against thresholds, and phase fractions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [
        ("eval/return_phase", "normalized eval return (sum r / T)"),
        ("J/phase", "constraint estimate J_k (dashed: d_k)"),
        ("phase_fraction/phase", "fraction of updates per phase"),
    ]
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.6))
    for ax, (prefix, title) in zip(axes, panels):
        for name, rows in runs.items():
            keys = sorted({k for r in rows for k in r if k.startswith(prefix)})
            for k in keys:
                pts = [(r["env_steps"], r[k]) for r in rows if r.get(k) is not None]
                if pts:
                    x, y = zip(*pts)
                    label = f"{name} {k[len(prefix) - len('phase'):]}" if len(runs) > 1 else k[len(prefix) - len("phase"):]
                    (line,) = ax.plot(x, y, label=label)
                    if prefix == "J/phase":
                        thr = [r.get("threshold/" + k[2:]) for r in rows]
                        thr = [t for t in thr if t is not None]
                        if thr:
                            ax.axhline(thr[-1], ls="--", color=line.get_color(), lw=0.8)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("env steps")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
