"""The host side of training: run folders, the chunk loop, logging, evaluation and checkpoints.

Python only wakes up between compiled chunks (`trainer.run_chunk`). Everything a resumed run
needs lives in the checkpointed TrainState, and evaluation keys derive from (seed, env_steps),
so a run resumed from any checkpoint writes the same metrics lines as one that never stopped.
Only the wall-clock fields (`WALL_CLOCK_KEYS`) differ between such runs.

One loop serves a single run and a sweep. A sweep is the same program vmapped over a leading
run axis: one compiled chunk trains every grid point, and each grid point still gets a run
folder of its own (config.yaml, metrics.jsonl, summary.json, curves, actor checkpoints), so
evaluation treats it like any other run. The full stacked state is checkpointed at the sweep's
root, which is what `--resume` continues.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import signal
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Mapping, Sequence

import jax
import numpy as np

from cmsac_jax import compile_cache
from cmsac_jax import config as config_lib
from cmsac_jax import figures
from cmsac_jax import interrupts
from cmsac_jax import parallel
from cmsac_jax.checkpoint import Checkpointer, move_aside
from cmsac_jax.interrupts import held_interrupt, raise_if_stopped
from cmsac_jax.run_dir import (BEST_DIR, CheckpointError, RunError, check_resume_config, num_chunks,
                               prepare_run_dir, steps_per_chunk, write_whole)
from cmsac_jax.training import check_backend

WALL_CLOCK_KEYS = ("wall_s", "env_steps_per_s")
# Crash injection for the resume tests: SIGKILL this process once the metrics line of this env
# step is written and every checkpoint saved so far (this step's too) is on disk, as a kill -9 would;
# "STEP:TERM" sends SIGTERM instead, as a scheduler's preemption does.
KILL_AT_ENV_VAR = "CMSAC_KILL_AT_STEP"


def _to_python(x: Any) -> Any:
    x = np.asarray(x)
    if x.ndim == 0:
        v = x.item()
        if isinstance(v, float) and not math.isfinite(v):
            return None
        return v
    return [_to_python(v) for v in x]


def _crossed(prev_steps: int, steps: int, every: int) -> bool:
    return steps // every > prev_steps // every


def score_key(row: dict) -> str:
    """The measure that ranks a sweep's runs and picks a run's best checkpoint: the task's
    target reward where the report names it (train.py's aliases), else the last phase's return."""
    if "eval/target_reward" in row:
        return "eval/target_reward"
    phases = sorted(k for k in row if k.startswith("eval/return_phase"))
    return phases[-1] if phases else "eval/episode_length"


def settle_best(run_out: str, resumed_step: int) -> None:
    """Before a run trains on from `resumed_step` (0: from the start): steps of `<run>/best/`
    saved after it belong to the training that was cut off, and unreadable ones to none; both
    are moved aside to `<run>/best.replaced/` (kept, never deleted), so that what best/ holds
    always matches a line of the metrics that the run keeps. Done whether or not the resumed
    run keeps a best (train.keep_best)."""
    set_aside_after(os.path.join(run_out, BEST_DIR), resumed_step)


def set_aside_after(directory: str, resumed_step: int) -> None:
    """Moves the steps of a checkpoint folder saved after `resumed_step`, and unreadable ones,
    to `<directory>.replaced/` (kept, never deleted), so that the resumed run can save those
    steps again: a best (settle_best), or a sweep run's own actor checkpoints, which a kill
    may have committed before the sweep's checkpoint of the same step."""
    if not os.path.isdir(directory):
        return
    reader = Checkpointer(directory, read_only=True)
    try:
        aside = []
        for step in reader.steps():
            try:
                reader.meta(step)
                readable = True
            except Exception:  # a damaged step: orbax raises many kinds of errors
                readable = False
            if step > resumed_step or not readable:
                aside.append(step)
    finally:
        reader.close()
    if aside:
        replaced = move_aside(directory, aside, "replaced")
        print(f"moved {directory} step(s) {aside} aside to {replaced}: saved after the checkpoint the run "
              f"resumes from (env step {resumed_step}), or unreadable", file=sys.stderr)


def read_best(run_out: str) -> dict | None:
    """The best evaluation that `<run>/best/` holds (its newest step: a step is saved only when it
    beats every earlier one), read only; None without one."""
    directory = os.path.join(run_out, BEST_DIR)
    if not os.path.isdir(directory):
        return None
    reader = Checkpointer(directory, read_only=True)
    try:
        steps = reader.steps()
        if not steps:
            return None
        meta = reader.meta(steps[-1])
        return {"env_steps": steps[-1], "metric": meta["metric"], "value": float(meta["value"]),
                "since_env_steps": int(meta.get("since_env_steps", 0))}
    finally:
        reader.close()


class BestActor:
    """A run's best evaluation since training began (train.keep_best) and its actor, in
    `<run>/best/`: a step is saved only when it scores higher than every earlier one (a tie
    keeps the earlier), so the newest step is the best.

    Older steps are deleted only once no checkpoint that a resume could start from comes before
    the newer best (`prune`): a resumed run (after `settle_best`) finds in best/ the best as of
    its checkpoint, and beats that. `since`: the env step the best was first kept from (a run
    that started without one, or resumed with train.keep_best turned on, or from before it
    existed, keeps the best of its evaluations since that resume)."""

    def __init__(self, run_out: str, since: int):
        self.best = read_best(run_out)  # read_best's form, or None before the first best
        self.since = self.best["since_env_steps"] if self.best else since
        self.ckpt = Checkpointer(os.path.join(run_out, BEST_DIR), max_to_keep=None)

    def improves(self, env_steps: int, eval_row: Mapping) -> bool:
        """Whether this evaluation (after training began) scores higher than the best so far."""
        value = eval_row.get(score_key(eval_row))
        return env_steps > 0 and value is not None and value > (self.best["value"] if self.best else -math.inf)

    def save(self, env_steps: int, eval_row: Mapping, actor: Any, meta: dict) -> None:
        """Makes this evaluation the best and starts saving its actor's parameters."""
        key = score_key(eval_row)
        self.best = {"env_steps": env_steps, "metric": key, "value": float(eval_row[key]),
                     "since_env_steps": self.since}
        self.ckpt.save(env_steps, None, actor, dict(meta, **self.best))

    def prune(self, floor: int) -> None:
        """Deletes the steps older than the newest one at or before `floor`, the oldest env step a
        resume could start from: that one is the best as of any later checkpoint."""
        self.ckpt.wait()
        steps = self.ckpt.steps()
        older = [s for s in steps if s <= floor][:-1]
        for step in older:
            self.ckpt.delete(step)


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
    write_whole(path, "".join(json.dumps(r) + "\n" for r in rows))


def _append(path: str, row: dict) -> None:
    with open(path, "a") as f:
        f.write(json.dumps(row) + "\n")
        f.flush()
        os.fsync(f.fileno())


class _Progress:
    """A one-line progress bar on stderr with env steps/s and ETA."""

    def __init__(self, total: int, initial: int, enabled: bool):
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


EVAL_PROGRAMS = ("evaluate", "evaluate_variants")  # the names of `compile_loop`'s evaluation parts


def eval_parts_apart() -> bool:
    """Whether the runner compiles the evaluation's parts (the training path's rollout, and
    train.eval_trajectories') as programs of their own, side by side, rather than as one program.
    On a GPU machine they compile sooner apart: a paper run's programs with the square and the
    triangle from an empty cache in 42.7 s, against 45.7 s with one evaluation program (an H100,
    one row each, session 47, docs/performance.md). On a 2-core CPU the parts apart took 1.18-1.46x
    as long to compile beside the chunk as one program did."""
    return jax.default_backend() == "gpu"


def loop_programs(abstract: Any, init: Any, run_chunk: Any, evaluate: Sequence[Any],
                  init_args: tuple | None, eval_key: Any) -> dict:
    """The programs the chunk loop calls, as {name: (jitted function, arguments to compile it
    for)} (`compile_loop`'s functions; each part of the evaluation a program of its own, named as
    in EVAL_PROGRAMS); init_args None leaves init out (a restored state)."""
    programs = {"chunk": (run_chunk, (abstract,))}
    if len(evaluate) > len(EVAL_PROGRAMS):
        raise ValueError(f"{len(evaluate)} evaluation programs; the runner names {len(EVAL_PROGRAMS)} "
                         f"({', '.join(EVAL_PROGRAMS)}): add a name to EVAL_PROGRAMS for each new part")
    programs.update({name: (part, (abstract, eval_key)) for name, part in zip(EVAL_PROGRAMS, evaluate)})
    if init_args is not None:
        programs["init"] = (init, init_args)
    return programs


def compile_programs(programs: Mapping[str, tuple[Any, tuple]]) -> tuple[dict, float]:
    """Compiles each jitted function ahead of its first call, for its arguments (arrays or
    ShapeDtypeStructs), all at once: XLA compiles outside the GIL, so the evaluation program and
    `init` compile while the training chunk does. Returns ({name: compiled}, wall seconds)."""
    t = time.perf_counter()

    def compile_all() -> dict:
        with ThreadPoolExecutor(max_workers=len(programs)) as pool:
            futures = {name: pool.submit(lambda f=f, a=a: f.lower(*a).compile()) for name, (f, a) in programs.items()}
            return {name: future.result() for name, future in futures.items()}

    # a Ctrl-C or SIGTERM stops the wait, not only the compile's end (which it leaves running)
    compiled = interrupts.wait_for(compile_all, "compiling")
    return compiled, time.perf_counter() - t


@dataclasses.dataclass
class Run:
    """One grid point: its folder, config, and the metrics written so far."""

    out: str
    cfg: config_lib.Config
    rows: list = dataclasses.field(default_factory=list)

    @property
    def metrics_path(self) -> str:
        return os.path.join(self.out, "metrics.jsonl")


@dataclasses.dataclass
class RunResult:
    out: str
    runs: list
    summary: dict
    state: Any

    @property
    def rows(self) -> list:
        return self.runs[0].rows


def train_run(cfg, env, out, make_trainer, hyperparams_from_config, resume=False, aliases=None,
              progress=True, plot=True) -> RunResult:
    """Trains one run into `out` (a new folder, or an existing run with resume=True)."""
    return train_runs(cfg, [cfg], env, out, [out], make_trainer, hyperparams_from_config, batched=False,
                      resume=resume, aliases=aliases, progress=progress, plot=plot)


def _init_args(run_cfgs: Sequence[config_lib.Config], hyperparams_from_config: Callable, batched: bool) -> tuple:
    """The trainer's init arguments (a key and Hyperparams, stacked along the run axis when
    batched) and each run's root of evaluation keys, both from its seed."""
    seeds = [jax.random.PRNGKey(c.train.seed) for c in run_cfgs]
    init_keys = [jax.random.split(k)[0] for k in seeds]
    eval_roots = [jax.random.split(k)[1] for k in seeds]
    hps = [hyperparams_from_config(c.algo) for c in run_cfgs]
    if not batched:
        return (init_keys[0], hps[0]), eval_roots
    stack = lambda xs: jax.tree.map(lambda *a: np.stack(a), *xs)
    return (stack(init_keys), stack(hps)), eval_roots


def abstract_state(base_cfg: config_lib.Config, run_cfgs: Sequence[config_lib.Config], env: Any,
                   make_trainer: Callable, hyperparams_from_config: Callable) -> Any:
    """The stacked training state of a vmapped grid of runs, as shapes only (traced, nothing run or
    compiled): what a sweep weighs with plan_memory before it writes or trains anything."""
    init_args, _ = _init_args(run_cfgs, hyperparams_from_config, True)
    return jax.eval_shape(jax.vmap(make_trainer(base_cfg, env).init), *init_args)


def train_runs(
    base_cfg: config_lib.Config,
    run_cfgs: Sequence[config_lib.Config],
    env: Any,
    out: str,
    run_outs: Sequence[str],
    make_trainer: Callable,
    hyperparams_from_config: Callable,
    batched: bool,
    resume: bool = False,
    aliases: Mapping[str, str] | None = None,
    progress: bool = True,
    plot: bool = True,
    on_train: Callable[[], None] | None = None,
) -> RunResult:
    """The chunk loop for one run (batched=False) or a vmapped grid of runs (batched=True).

    Every run config shares `base_cfg`'s shapes; they differ only in traced hyperparameters and
    seeds. aliases: extra report names {new: existing_eval_key}, e.g.
    {"eval/target_reward": "eval/r_target"}, which also hold under every evaluation variant's
    prefix (eval/square/target_reward); the learner itself knows nothing of them. on_train is
    called once the runs are known to train (not already at their length), before any file is written.
    """
    aliases = dict(aliases or {})
    check_backend(base_cfg)
    mesh = parallel.make_mesh(base_cfg.train, len(run_cfgs) if batched else None)  # refuses bad layouts first
    prepare_run_dir(out, resume)
    if resume:
        check_resume_config(out, base_cfg)
    runs = [Run(o, c) for o, c in zip(run_outs, run_cfgs)]

    trainer = make_trainer(base_cfg, env)
    phases = tuple(getattr(env, "phase_names", ()))  # the learning curves' labels
    init_args, eval_roots = _init_args(run_cfgs, hyperparams_from_config, batched)

    if batched:
        actor_params = jax.vmap(trainer.actor_params)
        unstack = lambda tree, i: jax.tree.map(lambda x: x[i], tree)
        eval_keys = lambda steps: np.stack([jax.random.fold_in(k, steps) for k in eval_roots])
    else:
        actor_params = trainer.actor_params
        unstack = lambda tree, i: tree
        eval_keys = lambda steps: jax.random.fold_in(eval_roots[0], steps)

    abstract, shardings, init, run_chunk, evaluate = parallel.compile_loop(mesh, trainer, batched, init_args,
                                                                           eval_apart=eval_parts_apart())

    keep = base_cfg.train.keep_checkpoints
    # a new run's checkpoints/ comes after its config.yaml: a kill in between would leave a folder
    # that is neither empty nor a run (neither a new run nor --resume would take it)
    root_ckpt = Checkpointer(os.path.join(out, "checkpoints"), max_to_keep=keep) if resume else None
    state, start_chunk, wall_offset, episodes = None, 0, 0.0, [0] * len(runs)
    try:  # a refusal, or a run already at its length, closes the checkpointer before anything is written
        restored = root_ckpt.restore_latest(parallel.with_shardings(abstract, shardings)) if resume else None
        if restored is not None:
            state, meta = restored
            state = jax.device_put(state, shardings)  # places the zero-size leaves, rebuilt on the host
            start_chunk, step = int(meta["chunk"]), int(meta["step"])
            if step != start_chunk * steps_per_chunk(base_cfg):
                raise CheckpointError(
                    f"checkpoint {step} was written with a different chunk size (train.chunk_iterations "
                    f"x train.num_envs); resume with the run's own values of both")
            wall_offset = float(meta.get("wall_s", 0.0))
            for r in runs:
                r.rows = [row for row in read_metrics(r.metrics_path) if row["env_steps"] <= step]
                if not r.rows or r.rows[-1]["env_steps"] != step:
                    raise RunError(
                        f"--resume: {r.metrics_path} does not reach the checkpoint's env step {step} "
                        f"(it {'ends at ' + str(r.rows[-1]['env_steps']) if r.rows else 'is missing or empty'}): the "
                        f"run folder was removed or damaged, and --resume cannot rebuild its metrics; train again "
                        f"into another --out")
    except BaseException:
        if root_ckpt is not None:
            root_ckpt.close()
        raise
    if restored is not None:
        if start_chunk >= num_chunks(base_cfg):
            root_ckpt.close()
            actors = actor_params(state) if batched else None
            return _already_trained(out, runs, state, step, meta, base_cfg, plot, phases,
                                    (lambda i: unstack(actors, i)) if batched else None)
        print(f"resuming {out} from env step {step}", file=sys.stderr)
    elif resume:
        print(f"{out} has no checkpoint yet (stopped before its first save): training from the start",
              file=sys.stderr)
    if on_train is not None:
        on_train()
    os.makedirs(out, exist_ok=True)
    write_whole(os.path.join(out, "config.yaml"), config_lib.dump(base_cfg))
    for r in runs:
        os.makedirs(r.out, exist_ok=True)
        if batched:
            write_whole(os.path.join(r.out, "config.yaml"), config_lib.dump(r.cfg))
    resumed_from = step if restored is not None else 0
    if root_ckpt is None:
        root_ckpt = Checkpointer(os.path.join(out, "checkpoints"), max_to_keep=keep)
    if batched:  # each run's own actor checkpoints after the sweep's: the resumed run saves them again
        for r in runs:
            set_aside_after(os.path.join(r.out, "checkpoints"), resumed_from)
    run_ckpts = [root_ckpt] if not batched else [
        Checkpointer(os.path.join(r.out, "checkpoints"), max_to_keep=keep) for r in runs]
    if batched and restored is not None:
        actors = actor_params(state)
        save_missing_actors(run_ckpts, resumed_from, lambda i: unstack(actors, i), meta)
    for r in runs:
        settle_best(r.out, resumed_from)
    bests = [BestActor(r.out, resumed_from) for r in runs] if base_cfg.train.keep_best else []
    checkpointers = list({id(c): c for c in [root_ckpt, *run_ckpts, *(b.ckpt for b in bests)]}.values())
    def run_eval(state, env_steps: int) -> list[dict]:
        key = eval_keys(env_steps)
        ev = {k: v for part in jax.device_get([e(state, key) for e in evaluate]) for k, v in part.items()}
        # the training env's eval/... and each evaluation variant's eval/<variant>/...
        prefixes = {"eval/"} | {k[:k.rindex("/") + 1] for k in ev if k.startswith("eval/") and k.count("/") == 2}
        renames = {p + new[len("eval/"):]: p + old[len("eval/"):] for new, old in aliases.items() for p in prefixes}
        out_rows = []
        for i in range(len(runs)):
            d = {k: _to_python(v[i] if batched else v) for k, v in ev.items()}
            for new, old in renames.items():
                if old in d:
                    d[new] = d[old]
            # every line carries the latest evaluation; this says when it was measured
            d["eval/env_steps"] = env_steps
            out_rows.append(d)
        return out_rows

    # Every program the loop calls, compiled at once before it starts (after a restore, whose
    # shape check must refuse a mismatched config before any compilation).
    programs = loop_programs(abstract, init, run_chunk, evaluate, init_args if state is None else None, eval_keys(0))
    try:  # a stop here (a Ctrl-C, or a SIGTERM during the compile) closes the checkpointers, as the loop's does
        with compile_cache.counting() as cache:
            compiled, compile_s = compile_programs(programs)
        run_chunk, init = compiled["chunk"], compiled.get("init")
        evaluate = [compiled[name] for name in EVAL_PROGRAMS if name in compiled]
        print(cache.message("the training and evaluation programs", compile_s, len(programs)), file=sys.stderr)
        if state is None:
            state = init(*init_args)
            for r in runs:
                r.rows = []
        for r in runs:
            _rewrite_metrics(r.metrics_path, r.rows)
            if r.rows:
                episodes[runs.index(r)] = int(r.rows[-1].get("episodes", 0))

        latest_eval = [{k: v for k, v in (r.rows[-1] if r.rows else {}).items() if k.startswith("eval/")} for r in runs]
        if start_chunk == 0 and not runs[0].rows:
            latest_eval = run_eval(state, 0)
            for r, ev in zip(runs, latest_eval):
                r.rows.append({"env_steps": 0, "episodes": 0, "wall_s": 0.0, "env_steps_per_s": 0.0, **ev})
                _append(r.metrics_path, r.rows[-1])
    except KeyboardInterrupt:  # saves started before it (a resumed sweep's missing actors) finish first
        _close_all(checkpointers, raise_first=False)
        raise

    chunk_steps = steps_per_chunk(base_cfg)
    n_chunks = num_chunks(base_cfg)
    bar = _Progress(n_chunks * chunk_steps * len(runs), start_chunk * chunk_steps * len(runs), progress)
    t_start = time.time()
    finished = False
    try:
        for chunk in range(start_chunk, n_chunks):
            raise_if_stopped()  # a SIGTERM: after the compile, or after the last chunk's saves started
            t0 = time.time()
            state, m = run_chunk(state)
            m = jax.device_get(m)
            dt = time.time() - t0
            prev, env_steps = chunk * chunk_steps, (chunk + 1) * chunk_steps
            last = chunk == n_chunks - 1
            evaluated = _crossed(prev, env_steps, base_cfg.train.eval_every) or last
            if evaluated:
                latest_eval = run_eval(state, env_steps)
            wall = wall_offset + time.time() - t_start
            for i, r in enumerate(runs):
                mi = {k: _to_python(v[i] if batched else v) for k, v in m.items()}
                episodes[i] += int(mi.pop("train/episodes", 0) or 0)
                mi.pop("env_steps", None)
                row = {"env_steps": env_steps, "episodes": episodes[i], "wall_s": wall,
                       "env_steps_per_s": chunk_steps * len(runs) / max(dt, 1e-9), **mi, **latest_eval[i]}
                r.rows.append(row)
                _append(r.metrics_path, row)
            better = [i for i, b in enumerate(bests) if b.improves(env_steps, latest_eval[i])] if evaluated else []
            checkpoint = _crossed(prev, env_steps, base_cfg.train.checkpoint_every) or last
            if better or checkpoint:
                meta = {"chunk": chunk + 1, "wall_s": wall}
                actors = actor_params(state)
                with held_interrupt():
                    for i in better:
                        bests[i].save(env_steps, latest_eval[i], unstack(actors, i), meta)
                    if checkpoint:
                        # the checkpoints on disk before this one: the oldest a resume could start from
                        retained = root_ckpt.steps()
                        root_ckpt.save(env_steps, state, actors, meta)
                        if batched:
                            for i, c in enumerate(run_ckpts):
                                c.save(env_steps, None, unstack(actors, i), meta)
                        for b in bests if retained else ():
                            b.prune(retained[0])
            bar.update(chunk_steps * len(runs), _postfix(runs[0].rows[-1]))
            kill_at, _, kill_with = os.environ.get(KILL_AT_ENV_VAR, "").partition(":")
            if kill_at == str(env_steps):
                for c in checkpointers:
                    c.wait()  # the kill comes after every save started so far is on disk
                os.kill(os.getpid(), getattr(signal, f"SIG{kill_with or 'KILL'}"))
        if bests:  # once the last checkpoint is on disk, a resume starts from it: only the best is left
            root_ckpt.wait()
            for b in bests:
                b.prune(n_chunks * chunk_steps)
        finished = True
    finally:
        bar.close()
        _close_all(checkpointers, raise_first=finished)  # after a loop error, that error is the one to see

    summaries = [_write_summary(r, compile_s, plot, phases, b.best if b else None)
                 for r, b in zip(runs, bests or [None] * len(runs))]
    return RunResult(out=out, runs=runs, summary=summaries[0], state=state)


def _write_summary(r: Run, compile_s: float | None, plot: bool, phases: Sequence[str] = (),
                   best: dict | None = None) -> dict:
    """summary.json (and the learning curve) of a run from its metrics rows; best: its best
    evaluation's step, measure and value (read_best's form), where it keeps one."""
    # the XLA flags the programs ran under (gpu_graphs), so timings of two runs can be compared
    s = dict(run_summary(r.cfg, r.rows), compile_s=compile_s, xla_flags=os.environ.get("XLA_FLAGS", ""))
    if best is not None:
        s["best"] = best
    write_whole(os.path.join(r.out, "summary.json"), json.dumps(s, indent=2))
    if plot:
        _plot_run(r, phases, best)
    return s


def _plot_run(r: Run, phases: Sequence[str] = (), best: dict | None = None) -> None:
    name = os.path.basename(r.out.rstrip("/"))
    plot_learning_curves({name: r.rows}, os.path.join(r.out, "learning_curve.png"), phases,
                         trained_on={name: r.cfg.env.trajectory},
                         best={name: best["env_steps"]} if best else None)


def _already_trained(out: str, runs: Sequence[Run], state: Any, step: int, meta: dict, cfg: config_lib.Config,
                     plot: bool, phases: Sequence[str] = (), run_actor: Callable[[int], Any] | None = None) -> RunResult:
    """A resume of a run whose latest checkpoint is at or past train.total_env_steps: nothing is
    compiled or trained. Only what a kill after the last save left undone is done now: a sweep
    run's actor checkpoint of that step, from the sweep's (run_actor(i): run i's actor); the
    pruning of checkpoints/ to the run's own train.keep_checkpoints (orbax deletes the oldest
    only after the next save is on disk) and of best/ to its one best; a summary.json (its
    compile_s then unknown) and a learning curve. No other file is rewritten."""
    print(f"{out} has already trained to env step {step} (train.total_env_steps={cfg.train.total_env_steps}); "
          f"nothing to do: raise train.total_env_steps (--set train.total_env_steps=N) to train on", file=sys.stderr)
    keep = config_lib.load(os.path.join(out, "config.yaml")).train.keep_checkpoints  # as it trained: no --set of it
    ckpts = [Checkpointer(os.path.join(out, "checkpoints"), max_to_keep=None)]
    try:
        if run_actor is not None:
            for r in runs:  # a run's own steps after the sweep's last (a lowered total): not its run
                set_aside_after(os.path.join(r.out, "checkpoints"), step)
            ckpts += [Checkpointer(os.path.join(r.out, "checkpoints"), max_to_keep=None) for r in runs]
            save_missing_actors(ckpts[1:], step, run_actor, meta)
        for ckpt in ckpts:
            ckpt.wait()
            for old in ckpt.steps()[:-keep]:
                ckpt.delete(old)
    finally:
        for ckpt in ckpts:
            ckpt.close()
    for r in runs:
        settle_best(r.out, step)  # as a resume that trains on: an unreadable best is moved aside
        if os.path.isdir(os.path.join(r.out, BEST_DIR)):
            best = BestActor(r.out, step)
            try:
                best.prune(step)
            finally:
                best.ckpt.close()
    summaries = []
    for r in runs:
        try:
            with open(os.path.join(r.out, "summary.json")) as f:
                summaries.append(json.load(f))
        except (OSError, ValueError):  # none yet, or cut short by a kill (before it was written whole)
            summaries.append(_write_summary(r, None, plot, phases, read_best(r.out) if cfg.train.keep_best else None))
            continue
        if plot and not all(os.path.isfile(os.path.join(r.out, f"learning_curve.{kind}")) for kind in ("png", "pdf")):
            _plot_run(r, phases, summaries[-1].get("best"))
    return RunResult(out=out, runs=runs, summary=summaries[0], state=state)


def save_missing_actors(run_ckpts: Sequence[Checkpointer], step: int, actor_of: Callable[[int], Any],
                        meta: dict) -> None:
    """Saves each sweep run's own actor checkpoint of `step` that a kill kept from the disk, from
    the sweep's checkpoint of it (actor_of(i): run i's actor; meta: that checkpoint's)."""
    for i, ckpt in enumerate(run_ckpts):
        if step not in ckpt.steps():
            ckpt.save(step, None, actor_of(i), {k: meta[k] for k in ("chunk", "wall_s") if k in meta})


def _close_all(checkpointers: Sequence[Checkpointer], raise_first: bool = True) -> None:
    """Closes every checkpointer, each waiting for its save in flight, even if one fails; then
    re-raises the first failure (a background save that did not complete) if asked."""
    errors = []
    for c in checkpointers:
        try:
            c.close()
        except Exception as e:  # orbax re-raises a failed background save here
            errors.append(e)
            print(f"error: checkpoint save in {c.directory} failed: {type(e).__name__}: {e}", file=sys.stderr)
    if errors and raise_first:
        raise errors[0]


def _postfix(row: dict) -> dict:
    out = {"steps/s": f"{row['env_steps_per_s']:.3g}"}
    for k, v in row.items():
        if k.startswith("J/") and v is not None:
            out[k] = f"{v:.3g}"
    return out


def run_summary(cfg: config_lib.Config, rows: list[dict]) -> dict:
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


def plot_learning_curves(runs: Mapping[str, list[dict]], path: str, phase_names: Sequence[str] = (),
                         trained_on: Mapping[str, str] | None = None, groups: Mapping[str, str] | None = None,
                         best: Mapping[str, int] | None = None, evaluated: Mapping[str, int] | None = None) -> None:
    """Eval returns per phase, constraint estimates against thresholds, and phase fractions.

    The last two panels show only runs with constraint phases (C-MSAC: a run whose metrics have
    thresholds); an MSAC run's single critic set is no phase of the task. phase_names label the
    phases by index (phase 0 (lift)). Runs evaluated on variants of their env as well
    (eval/<variant>/..., train.eval_trajectories) get a fourth panel: the last phase's return
    on each variant, against the env trained on (dashed; trained_on names each run's path).

    Several runs: each run gets one colour in every panel (in run order, as evaluate.py's other
    figures), the phases (or paths) told apart by line style, the thresholds grey dots. The phase
    panels' legends name the colours (runs) and the line styles (phases or paths) apart, so that many
    runs stay readable; the variants panel of runs trained on different paths names each run's.
    groups: {run: group}, e.g. a sweep's setting over its seeds. When some runs share a group,
    each group gets one colour and its runs thin lines, with one legend entry per group.

    best: {run: env step} of the evaluation whose actor the run keeps in best/, marked by a
    dotted vertical line on the eval returns.
    evaluated: {run: env step} of the checkpoint that evaluate.py evaluated, marked on the eval
    returns by a dash-dot line: one grey line where every run is at the same step, else one in each
    run's (or group's) colour."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.ticker import EngFormatter, MaxNLocator

    panels = [
        ("eval/return_phase", "normalized eval return per phase (sum r / T)"),
        ("J/phase", r"constraint estimate $J_k$ (dashed: threshold $d_k$)"),
        ("phase_fraction/phase", "fraction of updates per phase"),
    ]

    def phase_text(phase: str) -> tuple[str, int]:
        i = int(re.search(r"[0-9]+$", phase).group())  # return_phase1, phase1 -> 1
        return (f"phase {i} ({phase_names[i]})" if i < len(phase_names) else f"phase {i}"), i

    group_of = {name: (groups or {}).get(name, name) for name in runs}
    grouped = len(set(group_of.values())) < len(runs)
    several = len(runs) > 1  # each run (or group) one colour, the same in every panel
    colors = {g: f"C{i % 10}" for i, g in enumerate(dict.fromkeys(group_of.values()))}
    labelled = set()
    keys = {}  # several runs, the phase panels: id(ax) -> ({run or group: colour}, {phase: line style})

    def draw(ax, name: str, x, y, what: str, style: str, factored: bool = True):
        """One run's line. Several runs: in its own colour, or (grouped) its group's, thin. In the
        phase panels (`factored`) the legend names the colours and the line styles apart (a run or
        group each, then a phase each: 8 seeds of 2 phases make 10 entries, not 16); the line's gid
        says which curve it is. In the variants panel of runs trained on different paths, each
        run or group's first line for `what` names both. A line of one point (a
        single evaluation) gets a marker, without which it would not show."""
        marker = dict(marker="o", ms=4) if len(x) == 1 else {}
        if not several:
            return ax.plot(x, y, ls=style, label=what, **marker)[0]
        who = group_of[name]
        thin = dict(lw=0.9, alpha=0.75) if grouped else {}
        if factored:
            colours, line_styles = keys.setdefault(id(ax), ({}, {}))
            colours.setdefault(who, colors[who])
            line_styles.setdefault(what, style)
            label = "_nolegend_"
        else:
            key = (id(ax), who, what)
            label = "_nolegend_" if key in labelled else f"{who}: {what}"  # a group's first line only
            labelled.add(key)
        line = ax.plot(x, y, ls=style, color=colors[who], label=label, **thin, **marker)[0]
        line.set_gid(f"{who}: {what}")
        return line

    styles = ("-", "--", ":", "-.")  # several runs: a phase's line style
    variant_styles = ("-", ":", "-.")  # several runs: a variant's, beside the dashed path trained on
    threshold_style = dict(ls=":", color="0.3", lw=1.5) if several else dict(ls="--", lw=0.8)

    # evaluation variants besides the training env (train.eval_trajectories: eval/<path>/...): the
    # last phase's return on each, the training env's own first (dashed)
    variant = re.compile(r"eval/([^/]+)/return_phase([0-9]+)$")
    matches = [m for rows in runs.values() for r in rows for m in map(variant.match, r) if m]
    last = max((int(m.group(2)) for m in matches), default=None)
    if last is not None:
        named = f" ({phase_names[last]})" if last < len(phase_names) else ""
        panels.append(("eval/variants", f"normalized eval return of phase {last}{named} on each eval path"))

    one_path = len({(trained_on or {}).get(name) for name in runs}) == 1  # every run trained on the same path

    def points(rows, k):
        return [(r["env_steps"], r[k]) for r in rows if r.get(k) is not None
                and (not k.startswith("eval/") or r.get("eval/env_steps", r["env_steps"]) == r["env_steps"])]

    fig, axes = figures.panel_grid(len(panels), 4.8, 3.5)
    for ax, (prefix, title) in zip(axes, panels):
        for name, rows in runs.items():
            if prefix == "eval/variants":
                found = sorted({m.group(1) for r in rows for m in map(variant.match, r)
                                if m and m.group(2) == str(last)})
                path_name = (trained_on or {}).get(name)
                own = f"{path_name} (trained on)" if path_name else "trained on"
                lines = [(own, f"eval/return_phase{last}", "--")] * bool(found)
                others = [(v, f"eval/{v}/return_phase{last}", variant_styles[j % 3] if several else "-")
                          for j, v in enumerate(found)]
                for what, k, ls in lines + others:
                    pts = points(rows, k)
                    if pts:
                        draw(ax, name, *zip(*pts), what, ls, factored=one_path)
                continue
            if not prefix.startswith("eval/") and not any(k.startswith("threshold/") for r in rows for k in r):
                continue  # MSAC: no constraint phases to estimate or select
            for k in sorted({k for r in rows for k in r if k.startswith(prefix)}):
                pts = points(rows, k)
                if not pts:
                    continue
                x, y = zip(*pts)
                phase = k.split("/")[-1]
                what, i = phase_text(phase)
                line = draw(ax, name, x, y, what, styles[i % len(styles)] if several else "-")
                if prefix == "J/phase":
                    thr = [r.get(f"threshold/{phase}") for r in rows if r.get(f"threshold/{phase}") is not None]
                    if thr:
                        ax.axhline(thr[-1], **{"color": line.get_color(), **threshold_style})
        colours, line_styles = keys.get(id(ax), ({}, {}))
        for who, color in colours.items():  # the factored legend: colours, then line styles in grey
            ax.plot([], [], color=color, label=who)
        for what, style in line_styles.items():
            ax.plot([], [], color="0.35", ls=style, label=what)
        if prefix == "eval/return_phase":
            for name, step in (best or {}).items():
                what = "best/" if len(runs) == 1 else f"{name}: best/"
                ax.axvline(step, ls=":", lw=1, color="0.45", label=f"{what} (env step {step:,})")
            at = set((evaluated or {}).values())
            if len(at) == 1:
                (step,) = at
                ax.axvline(step, ls="-.", lw=1, color="0.3", label=f"evaluated (env step {step:,})", gid="evaluated")
            elif at:
                for name, step in evaluated.items():
                    ax.axvline(step, ls="-.", lw=1, color=colors[group_of[name]], label="_nolegend_",
                               gid=f"{name}: evaluated")
                ax.plot([], [], ls="-.", lw=1, color="0.35", label="evaluated (each run's step, in its colour)")
        ax.set_title(title.replace("dashed: threshold", "grey dots: threshold") if several else title, fontsize=9)
        ax.set_xlabel("env steps")
        ax.xaxis.set_major_formatter(EngFormatter(sep=""))  # 120k, 1.5M: whole counts ran into each other
        ax.xaxis.set_major_locator(MaxNLocator(nbins=5))
        if not ax.get_legend_handles_labels()[0] and not prefix.startswith("eval/"):
            ax.text(0.5, 0.5, "no constraint phases (MSAC)", ha="center", va="center", transform=ax.transAxes,
                    fontsize=8, color="0.4")
            ax.set_xticks([])  # no data: the default 0-1 axis read as env steps of "200m, 400m"
            ax.set_yticks([])
    # one env-step axis for every panel: the estimates and fractions start at learning_starts, the
    # evaluations at step 0, and each panel's own range had its own ticks
    drawn = [ax for ax in axes if ax.has_data()]
    if drawn:
        span = (min(ax.get_xlim()[0] for ax in drawn), max(ax.get_xlim()[1] for ax in drawn))
        for ax in drawn:
            ax.set_xlim(span)
    # the runs' (or groups') colours are named once, under the figure, where panels repeat them
    figures.save_with_legends_below(fig, axes, path, vector=True, shared=list(colors) if several else ())
