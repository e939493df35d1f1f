"""Evaluate trained checkpoints on seen and unseen target paths and under disturbances.

    python evaluate.py --run runs/NAME [--run runs/OTHER ...] [--step N|best]    (a sweep's folder: all its runs)
        [--trajectories ellipse,s_curve,square,triangle] [--episodes 100]
        [--disturbance 0,5,10,20,40] [--video] [--video-size 640x480] [--video-plain] [--out DIR]

A run's whole evaluation is one compiled, vmapped program: all episodes of every trajectory and
of every disturbance magnitude at once, the deterministic policy (the actor's mean), and fixed
evaluation seeds, so two evaluations of the same checkpoint with the same arguments agree
exactly. The actor is the program's argument: runs with the same env and actor networks share
the program. Normalized rewards are an episode's sum of per-step reward divided by T, so steps
lost to an early termination count as zero.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import shutil
import sys
from dataclasses import dataclass, replace
from typing import Any, Callable, Sequence

import numpy as np


@functools.lru_cache(maxsize=None)
def egl_missing() -> bool:
    """Whether no EGL library loads, looked for as PyOpenGL looks for it: with MUJOCO_GL=egl,
    importing mujoco itself fails without one (an AttributeError deep in PyOpenGL), video or not.
    Probed once a process (`ldconfig` runs under find_library): the import's check and main's."""
    import ctypes
    import ctypes.util

    for name in dict.fromkeys(filter(None, (ctypes.util.find_library("EGL"), "libEGL.so.1", "libEGL.so"))):
        try:
            ctypes.CDLL(name)
            return False
        except OSError:
            continue
    return True


NO_EGL = ("this machine has no EGL library (libEGL.so.1), which offscreen rendering with MUJOCO_GL=egl needs: "
          "install one (`apt-get install libegl1 libgl1`, or the GPU driver's EGL), or use OSMesa "
          "(`apt-get install libosmesa6`, MUJOCO_GL=osmesa)")
# Headless offscreen rendering for --video; must be set before mujoco is imported. Only then, and
# only where an EGL library loads: a GPU machine may have none (mujoco would not import), and then
# the evaluation goes on without videos (GL_PROBLEM says why).
GL_PROBLEM = None
if "--video" in sys.argv and not os.environ.get("MUJOCO_GL"):
    if egl_missing():
        GL_PROBLEM = NO_EGL
    else:
        os.environ["MUJOCO_GL"] = "egl"

EVAL_SEED = 20230502  # fixed: evaluations of one checkpoint agree exactly
TERMINATIONS = ("term_ball_edge", "term_ground", "term_anchor_low", "term_nonfinite")
MAX_VIDEO = (1280, 960)  # the scene's offscreen buffer (envs/scene.py)
CAPTIONED = ("r_lift", "r_target", "on_target")  # the per-step metrics a video's caption shows


class EvalError(ValueError):
    pass


def _step(text: str) -> int | str:
    if text == "best":
        return text
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give a checkpoint's env step (an integer) or 'best'") from None


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--run", action="append", required=True,
                   help="run folder (repeat to compare runs); a sweep's folder stands for all its runs")
    p.add_argument("--step", type=_step, default=None,
                   help="checkpoint step, or 'best': the actor of each run's best evaluation while training "
                        "(train.keep_best; chosen on the training path) (default: the latest)")
    p.add_argument("--trajectories", default="ellipse,s_curve,square,triangle",
                   help="paths to evaluate on, comma-separated (default: ellipse,s_curve,square,triangle)")
    p.add_argument("--episodes", type=int, default=100, help="episodes per path and magnitude (default: 100)")
    p.add_argument("--disturbance", default="0,5,10,20,40",
                   help="robustness sweep on each run's training path: standard deviations in newtons of the "
                        "Gaussian force added to every anchor force every 10 steps; '' to skip (default: 0,5,10,20,40)")
    p.add_argument("--video", action="store_true", help="render one episode per trajectory to MP4")
    p.add_argument("--video-size", default=None, help="with --video: WIDTHxHEIGHT of the videos, multiples of 8 up to "
                                                             f"{MAX_VIDEO[0]}x{MAX_VIDEO[1]} (default: 640x480)")
    p.add_argument("--video-plain", action="store_true",
                   help="with --video: frames without their caption (run, path, checkpoint step; time and the "
                        "step's lift and target rewards, and whether the ball is on the target)")
    p.add_argument("--out", default=None, help="output folder, never overwritten (default: <run>/eval, <run>/eval-<step> with --step, or evals/<a>-vs-<b> for several runs, evals/<a>-vs-<b>-<step> with --step; a name two runs share gets as many parent folders' names in front as tell them apart; one folder named twice, its position)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p.parse_args(argv)


@dataclass
class LoadedRun:
    name: str
    path: str
    cfg: Any
    step: int
    actor: Any
    policy: Callable  # (actor_params, obs, key=None) -> actions
    program_key: str  # what the evaluation programs depend on besides the actor params
    best: dict | None = None  # --step best: the training evaluation that chose it (metric, value)


def _parse_list(text: str, kind, what: str) -> list:
    items = [t.strip() for t in text.split(",") if t.strip()]
    try:
        return [kind(t) for t in items]
    except ValueError:
        raise EvalError(f"--{what}: cannot read {text!r}; expected comma-separated values such as 0,5,10") from None


def _video_size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise EvalError(f"--video-size: cannot read {text!r}; expected WIDTHxHEIGHT such as 640x480") from None
    if not (8 <= width <= MAX_VIDEO[0] and 8 <= height <= MAX_VIDEO[1]) or width % 8 or height % 8:
        raise EvalError(f"--video-size {text}: width and height must be multiples of 8, at most "
                        f"{MAX_VIDEO[0]}x{MAX_VIDEO[1]} (the scene's offscreen buffer)")
    return width, height


def validate_args(args) -> tuple[list[str], list[float], tuple[int, int]]:
    import envs

    trajectories = list(dict.fromkeys(_parse_list(args.trajectories, str, "trajectories")))  # each once
    bad = [t for t in trajectories if t not in envs.TRAJECTORIES]
    if not trajectories:
        raise EvalError(f"--trajectories: none given; choose from {', '.join(envs.TRAJECTORIES)}")
    if bad:
        raise EvalError(f"--trajectories: unknown {', '.join(bad)}; choose from {', '.join(envs.TRAJECTORIES)}")
    if args.episodes <= 0:
        raise EvalError(f"--episodes: must be > 0, got {args.episodes}")
    mags = list(dict.fromkeys(_parse_list(args.disturbance, float, "disturbance")))
    if not all(math.isfinite(m) and m >= 0 for m in mags):
        raise EvalError(f"--disturbance: magnitudes must be finite numbers >= 0, got {args.disturbance}")
    mags.sort()  # the robustness table and curves run from the smallest magnitude up
    for i, run in enumerate(args.run):
        if os.path.realpath(run) in map(os.path.realpath, args.run[:i]):
            raise EvalError(f"--run {run}: given twice; give each run (or sweep) once")
        if not os.path.exists(run):
            raise EvalError(f"--run {run}: does not exist; point --run at a folder made by train.py")
        if not os.path.isfile(os.path.join(run, "config.yaml")):
            raise EvalError(f"--run {run}: not a run folder (no config.yaml); point --run at a folder made by train.py")
    if args.video_size is not None and not args.video:
        raise EvalError("--video-size sets the size of the videos that --video renders; add --video, or drop "
                        "--video-size")
    if args.video_plain and not args.video:
        raise EvalError("--video-plain renders the videos of --video without their captions; add --video, or "
                        "drop --video-plain")
    return trajectories, mags, _video_size(args.video_size or "640x480")


def default_names(paths: list[str]) -> list[str]:
    """The --run folders' names for the default --out, by `run_labels`' rule with '-' for '/':
    each folder's own name; where two share it, as many parent names in front as tell them apart
    (a-run-000, b-run-000); where none can (one folder named twice), its position."""
    return file_names(run_labels([(own_name(p), p) for p in paths]))


def own_name(path: str) -> str:
    """A --run folder's name in reports: its own, or SWEEP/run-NNN for a sweep's run, as when the
    whole sweep is evaluated."""
    from cmsac_jax.run_dir import sweep_of

    name = os.path.basename(os.path.normpath(path))
    sweep = sweep_of(path)
    return name if sweep is None else f"{os.path.basename(os.path.normpath(sweep))}/{name}"


def file_names(labels: list[str]) -> list[str]:
    """Runs' labels as parts of file and folder names: '-' for '/' (SWEEP-run-NNN); where two then
    read alike (a/b-c and a-b/c), the later one's position in front."""
    names = []
    for i, label in enumerate(labels):
        name = label.replace("/", "-")
        names.append(f"{i}-{name}" if name in names else name)
    return names


def expand_runs(paths: list[str]) -> tuple[list[tuple[str, str]], list[dict]]:
    """Every run the --run folders name, as (name, folder): a sweep's folder stands for all its
    runs, named SWEEP/run-NNN; names that two runs share are told apart (`run_labels`).
    Also, per sweep, its axes and each run's name and grid settings."""
    from cmsac_jax.run_dir import sweep_of
    from cmsac_jax.sweep_grid import grid

    runs, sweeps, given_as = [], [], []  # given_as: the --run that named each run
    for path in paths:
        cfg = read_run_config(path)
        name = os.path.basename(os.path.normpath(path))
        parent = os.path.dirname(os.path.normpath(path))
        if name.startswith("program-") and sweep_of(path) is not None:
            raise EvalError(f"--run {path}: holds one program's training state of the sweep {parent}, not runs; "
                            f"evaluate the sweep (--run {parent}) or its runs ({parent}/run-000 ...)")
        if not cfg.sweep.axes:
            runs.append((own_name(path), path))
            given_as.append(path)
            continue
        members = []
        for i, (settings, _) in enumerate(grid(cfg)):
            run = os.path.join(path, f"run-{i:03d}")
            if not os.path.isfile(os.path.join(run, "config.yaml")):
                raise EvalError(f"--run {path}: the sweep has no {run}; if it has not trained that run yet, "
                                f"finish it first (python train.py --out {path} --resume). A run folder removed "
                                f"from a finished sweep cannot be rebuilt: evaluate its other runs by name")
            members.append({"index": len(runs), "settings": settings})
            runs.append((f"{name}/run-{i:03d}", run))
            given_as.append(path)
        sweeps.append({"axes": {k: list(v) for k, v in cfg.sweep.axes.items()}, "runs": members,
                       "same_but_seeds": same_but_seeds(cfg)})
    seen = {}
    for given, (_, run) in zip(given_as, runs):
        first = seen.setdefault(os.path.realpath(run), given)
        if first != given:
            raise EvalError(f"--run {given}: names the run {run}, which --run {first} names as well (a sweep "
                            "stands for all its runs); give each run once: the sweep, or some of its runs")
    for _, run in runs:
        if not os.path.isdir(os.path.join(run, "checkpoints")):
            raise EvalError(f"--run {run}: has no checkpoints/ folder; it has not saved a checkpoint yet")
    runs = list(zip(run_labels(runs), (path for _, path in runs)))
    for sweep in sweeps:
        for member in sweep["runs"]:
            member["run"] = runs[member.pop("index")][0]
        # named as its runs are (a/seeds and b/seeds for two sweeps of one folder name)
        sweep["sweep"] = sweep["runs"][0]["run"].rsplit("/run-", 1)[0]
    return runs, sweeps


def same_but_seeds(cfg) -> str | None:
    """A sweep over seeds less its seeds: its config and its other axes, as text. Two sweeps with
    the same text are parts of one study (seeds 0-3 trained in one call, 4-7 in the next). None for
    a sweep without a seed axis."""
    from cmsac_jax import config as config_lib
    from cmsac_jax.sweep_grid import find_seed_axis

    seed_axis = find_seed_axis(cfg.sweep.axes)
    if seed_axis is None:
        return None
    axes = {a: () if a == seed_axis else v for a, v in cfg.sweep.axes.items()}
    return config_lib.dump(replace(cfg, train=replace(cfg.train, seed=0), sweep=config_lib.SweepConfig(axes=axes)))


def studies(sweeps: list[dict]) -> list[dict]:
    """expand_runs' sweeps with those that differ only in their seeds joined, in order, as one
    sweep named 'a + b': its groups over seeds hold the runs of all its parts. Sweeps that share a
    seed (one folder given twice, or a rerun) stay apart."""
    from cmsac_jax.sweep_grid import find_seed_axis

    out: list[dict] = []
    for s in sweeps:
        seed_axis = find_seed_axis(s["axes"])
        into = next((o for o in out if s["same_but_seeds"] is not None and o["same_but_seeds"] == s["same_but_seeds"]
                     and not set(o["axes"][seed_axis]) & set(s["axes"][seed_axis])), None)
        if into is None:
            out.append(dict(s, axes=dict(s["axes"]), runs=list(s["runs"])))
        else:
            into["axes"][seed_axis] = into["axes"][seed_axis] + s["axes"][seed_axis]
            into["runs"] += s["runs"]
            into["sweep"] += " + " + s["sweep"]
    return out


def run_labels(runs: list[tuple[str, str]]) -> list[str]:
    """The runs' names in reports: each its own (a folder's name, or SWEEP/run-NNN); where two
    share one, as many parent folders in front as tell them apart (a/run-000, b/run-000), and
    where none can (one folder named twice), its position (0-run-000)."""
    parts = [os.path.normpath(os.path.abspath(path)).split(os.sep) for _, path in runs]
    depth = [name.count("/") + 1 for name, _ in runs]
    while True:
        names = ["/".join(p[-d:]) for p, d in zip(parts, depth)]
        grow = [i for i, n in enumerate(names) if depth[i] < len(parts[i]) - 1
                and len({tuple(parts[j]) for j, m in enumerate(names) if m == n}) > 1]
        if not grow:
            break
        for i in grow:
            depth[i] += 1
    return [f"{i}-{n}" if names.count(n) > 1 else n for i, n in enumerate(names)]


def read_run_config(path: str, drop_sweep: bool = False) -> Any:
    """A run folder's config.yaml as its typed config, or an EvalError naming the file."""
    import yaml

    import envs
    from cmsac_jax import config as config_lib

    file = os.path.join(path, "config.yaml")
    try:
        with open(file) as f:
            raw = yaml.safe_load(f) or {}
        if not isinstance(raw, dict):
            raise config_lib.ConfigError("it does not hold a mapping")
        if drop_sweep:
            raw.pop("sweep", None)
        return config_lib.build(raw, envs.config_class((raw.get("env") or {}).get("name", "tray_balance")))
    except (yaml.YAMLError, ValueError) as e:  # ConfigError, and an unknown env.name, are ValueErrors
        raise EvalError(f"--run {path}: {file} does not load ({e}); restore it as train.py wrote it") from None


def load_run(path: str, step: int | None, name: str) -> LoadedRun:
    """Reads the run's config and only the actor part of its checkpoint (name: expand_runs')."""
    import jax

    import envs
    from cmsac_jax.checkpoint import Checkpointer
    from cmsac_jax.run_dir import BEST_DIR
    from cmsac_jax.training import Hyperparams, make_trainer

    cfg = read_run_config(path, drop_sweep=True)
    best = step == "best"
    ckpt = Checkpointer(os.path.join(path, BEST_DIR if best else "checkpoints"), read_only=True)
    try:  # closed on a refusal too
        steps = ckpt.steps()
        if not steps:
            raise EvalError(f"--run {path}: no finished checkpoint in {ckpt.directory}")
        if step is None or best:
            step = steps[-1]
        elif step not in steps:
            raise EvalError(f"--step {step}: {path} has no checkpoint at that step; it has {', '.join(map(str, steps))}")
        env = envs.from_config(cfg.env)
        trainer = make_trainer(cfg, env)
        abstract = trainer.actor_params(jax.eval_shape(trainer.init, jax.random.PRNGKey(0),
                                                       Hyperparams.from_config(cfg.algo)))
        try:
            actor, meta = ckpt.restore_actor(step, abstract)
        except Exception as e:
            raise EvalError(
                f"--run {path}: the actor in checkpoint {step} does not match the shapes of its config.yaml "
                f"({type(e).__name__}: {str(e)[:300]}); was config.yaml edited after training?"
            ) from None
    finally:
        ckpt.close()
    _check_shapes(actor, abstract, path, step)
    # the env, the actor's networks and their matmul precision make the policy's program (so
    # C-MSAC's and MSAC's actors share it); the actor's values are its argument
    nets = trainer.nets
    program_key = repr((cfg.env, nets.num_agents, nets.agent_obs_size, nets.agent_action_size, nets.hidden_sizes,
                        nets.kernel, cfg.algo.matmul_precision))
    return LoadedRun(name=name, path=path, cfg=cfg, step=step, actor=actor, policy=trainer.policy,
                     program_key=program_key,
                     best={"metric": meta["metric"], "value": meta["value"]} if best else None)


def say_steps(runs: list[LoadedRun], best: bool) -> None:
    """Which step each run is evaluated at (the terminal said it nowhere: only eval.md did), in one
    line for runs at one step; and which runs have no summary.json, i.e. may still be training."""
    what = "best/ actor" if best else "checkpoint"
    if len(runs) > 3 and len({r.step for r in runs}) == 1:
        print(f"evaluating the {len(runs)} runs' {what}s of env step {runs[0].step:,}", file=sys.stderr)
    else:
        for r in runs:
            print(f"evaluating {r.name}: its {what} of env step {r.step:,}", file=sys.stderr)
    for r in runs:
        summary = os.path.join(r.path, "summary.json")
        if not os.path.isfile(summary):
            print(f"note: {r.name} has no summary.json: it may still be training (to env step "
                  f"{r.cfg.train.total_env_steps:,}), and a later checkpoint may score differently", file=sys.stderr)
            continue
        summarized, latest = _summarized_steps(summary), max(_saved_steps(r.path), default=0)
        if summarized is not None and summarized < latest:  # a --resume to a longer run, going on or stopped
            print(f"note: {r.name}'s summary.json is of env step {summarized:,}, but it has trained on to a "
                  f"checkpoint of step {latest:,}: a --resume may still be training it (to env step "
                  f"{r.cfg.train.total_env_steps:,}), and a later checkpoint may score differently", file=sys.stderr)


def _summarized_steps(path: str) -> int | None:
    """The env steps that a run's summary.json says it trained, or None if unreadable."""
    try:
        with open(path) as f:
            return int(json.load(f)["env_steps"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _saved_steps(path: str, best: bool = False) -> list[int]:
    """The finished steps of a run folder's checkpoints/ (best/ with `best`), without opening them:
    orbax names a step's folder by its env step, and one being written has a suffix."""
    from cmsac_jax.run_dir import BEST_DIR

    directory = os.path.join(path, BEST_DIR if best else "checkpoints")
    return sorted(int(n) for n in os.listdir(directory) if n.isdigit()) if os.path.isdir(directory) else []


def default_out(paths: list[str], step) -> str:
    """The output folder when --out is not given: <run>/eval (eval-<step> with --step) for one
    --run, else evals/<a>-vs-<b> (-<step>)."""
    if len(paths) == 1:
        return os.path.join(paths[0], "eval" if step is None else f"eval-{step}")
    return os.path.join("evals", "-vs-".join(default_names(paths)) + ("" if step is None else f"-{step}"))


def existing_output(out: str, folders: list[tuple[str, str]], step, defaulted: list[str] | None) -> str:
    """Why an existing `out` is refused, and the way on. Where it holds the evaluation of a run at
    another step than the run's latest checkpoint (as `<run>/eval` does once a --resume trained on),
    it names both steps: the folder's name alone would not tell that it is out of date. defaulted:
    the --run paths when `out` is their default folder (None: --out named it), whose evaluation
    names its runs as this one does; then, where every run's latest is one step, --step that step
    is the way on."""
    refused = f"{out} already exists and is never overwritten"
    try:
        with open(os.path.join(out, "eval.json")) as f:
            entries = [(name, e["path"], int(e["step"])) for name, e in json.load(f)["runs"].items()
                       if "best" not in e]  # a best/ actor's step is not the latest's
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        entries = []
    by_path = {os.path.realpath(path): held for _, path, held in entries}  # paths as given then, from where
    by_name = {name: held for name, _, held in entries}
    latest = {path: steps[-1] for _, path in folders if (steps := _saved_steps(path))}
    moved = []
    for name, path in folders if step is None else ():
        old = by_path.get(os.path.realpath(path), by_name.get(name) if defaulted is not None else None)
        if path in latest and old is not None and old != latest[path]:
            moved.append((path, old, latest[path]))
    if not moved:
        return f"{refused}; choose another folder with --out"
    said = "; ".join(f"{path} at env step {old:,} (its latest checkpoint is now env step {new:,})"
                     for path, old, new in moved)
    way = "choose another folder with --out"
    if defaulted is not None and len(set(latest.values())) == 1:
        (new,) = set(latest.values())
        way = f"evaluate the latest with --step {new} (it writes {default_out(defaulted, new)}), or {way}"
    return f"{refused}: it holds the evaluation of {said}; {way}"


def _check_shapes(actor, abstract, path, step) -> None:
    import jax

    got = [np.shape(x) for x in jax.tree.leaves(actor)]
    want = [tuple(x.shape) for x in jax.tree.leaves(abstract)]
    if got != want:
        raise EvalError(f"--run {path}: checkpoint {step} holds actor shapes {got}, but its config.yaml needs {want}")


# --------------------------------------------------------------------------- the compiled evaluation


def evaluation_program(env, policy_fn: Callable, episodes: int, cells: list[tuple[str, float]],
                       video_cells: tuple[int, ...] = ()) -> Callable:
    """All episodes of every cell, a (trajectory family, disturbance magnitude) pair, in one
    program, as `run(params, seed=EVAL_SEED) -> [per-episode arrays of each cell]`.

    env: a TrayBalance over the cells' families (``envs.make(..., trajectory=(...))``), or over
    the one family they share. Every cell runs the same `episodes` episodes (the same reset
    keys), so a cell's numbers do not depend on the other cells (to float rounding: vectorized
    code may round differently at another number of copies). policy_fn(params, obs
    (copies, obs_size), key) -> actions (copies, action_size); a learned actor is evaluated
    deterministically (it ignores the key). The params are the program's argument, so runs with
    the same env and networks share one traced and compiled program. Magnitudes are in newtons
    (std of the Gaussian kick per force component; the env's `disturbance_scale` is in action
    units). Each cell's dict holds per-episode numpy arrays: normalized target/lift reward,
    on-target ratio, length, termination flags; the cells in `video_cells` also hold, under
    "_video", what a video of their first episode needs step by step: the physics and arm joint
    angles, the target's world position and the caption's metrics (`write_video`).
    """
    import jax
    import jax.numpy as jnp

    from cmsac_jax import interrupts
    from cmsac_jax.acting import rollout

    several = not isinstance(env.trajectory, str)
    missing = sorted({t for t, _ in cells} - set(env.trajectories))
    if missing or not cells:
        raise ValueError(f"cells {cells}: the env follows {env.trajectories}; build it over {missing or 'some cells'}")
    n, T = len(cells), env.episode_length
    family = np.repeat([env.trajectories.index(t) for t, _ in cells], episodes).astype(np.int32)
    scale = np.repeat(np.float32([m for _, m in cells]) / np.float32(env.config.action_scale), episodes)

    def program(params, key):
        keys = jnp.concatenate([jax.random.split(key, episodes)] * n)  # the same episodes in every cell
        states = jax.vmap(env.reset)(keys, jnp.asarray(family)) if several else jax.vmap(env.reset)(keys)
        states = states.replace(info=dict(states.info, disturbance_scale=jnp.asarray(scale)))
        policy = lambda obs, k: policy_fn(params, obs, k)
        copies = tuple(c * episodes for c in video_cells)
        res = rollout(env, policy, states, T, jax.random.fold_in(key, 1), copies)
        out = {
            "target_reward": res.metric_sums["r_target"] / T,
            "lift_reward": res.metric_sums["r_lift"] / T,
            "on_target_ratio": res.metric_sums["on_target"] / T,
            "length": res.length,
            "truncated": res.metric_sums["truncated"],
            **{t: res.metric_sums[t] for t in TERMINATIONS},
        }
        video = None
        if copies:
            ps = res.states.pipeline_state  # leaves (T, len(copies), ...)
            video = {"qpos": ps.data.qpos, "arm_qpos": ps.arm_qpos, "target": jax.vmap(jax.vmap(env.target_world))(ps),
                     **{k: res.states.metrics[k] for k in CAPTIONED}}  # the caption's, step by step
        return {k: v.reshape(n, episodes) for k, v in out.items()}, video

    compiled = jax.jit(program)

    def run(params, seed: int = EVAL_SEED) -> list[dict]:
        # compiled (the first time) and run in a thread, so that a stop does not wait for either
        out, video = interrupts.wait_for(lambda: jax.device_get(compiled(params, jax.random.PRNGKey(seed))),
                                         "evaluating")  # to the host once
        per_cell = [{k: np.asarray(v[c]) for k, v in out.items()} for c in range(n)]
        for i, c in enumerate(video_cells):
            per_cell[c]["_video"] = {k: v[:, i] for k, v in video.items()}
        return per_cell

    return run


def summarize(per_episode: dict) -> dict:
    length = per_episode["length"]
    return {
        "target_reward_mean": float(np.mean(per_episode["target_reward"])),
        "target_reward_std": float(np.std(per_episode["target_reward"])),
        "lift_reward_mean": float(np.mean(per_episode["lift_reward"])),
        "lift_reward_std": float(np.std(per_episode["lift_reward"])),
        "on_target_ratio_mean": float(np.mean(per_episode["on_target_ratio"])),
        "on_target_ratio_std": float(np.std(per_episode["on_target_ratio"])),
        "on_target_ratio": [float(x) for x in per_episode["on_target_ratio"]],
        "episode_length_mean": float(np.mean(length)),
        "episode_lengths": [int(x) for x in length],
        "episodes": int(length.shape[0]),
        "terminations": {t[len("term_"):]: int(np.sum(per_episode[t] > 0)) for t in TERMINATIONS}
        | {"truncated": int(np.sum(per_episode["truncated"] > 0))},
    }


# --------------------------------------------------------------------------- outputs


def write_markdown(result: dict, path: str) -> None:
    lines = ["# Evaluation", ""]
    runs = result["runs"]
    swept = any("settings" in r for r in runs.values())  # a sweep's runs: their grid points as a column
    lines += ["| run | step | training path | algo |" + (" sweep settings |" if swept else ""),
              "|---|---|---|---|" + ("---|" if swept else "")]
    for name, r in runs.items():
        settings = ", ".join(f"{k}={v}" for k, v in r.get("settings", {}).items()) or "-"
        step = r["step"] if "best" not in r else \
            f"{r['step']} (best {r['best']['metric']} in training: {r['best']['value']:.3f})"
        lines.append(f"| {name} | {step} | {r['trained_on']} | {r['algo']} |" + (f" {settings} |" if swept else ""))
    lines += ["", f"{result['episodes']} episodes per path and per disturbance magnitude, from the same starts in each; evaluation seed "
              f"{result['seed']}.", "", "## Per trajectory (mean ± std over episodes; rewards are sum r / T)", "",
              "| trajectory | run | target reward | lift reward | on-target ratio | episode length | terminations |",
              "|---|---|---|---|---|---|---|"]
    trajs = list(next(iter(runs.values()))["trajectories"])
    for t in trajs:
        for name, r in runs.items():
            s = r["trajectories"][t]
            term = ", ".join(f"{k} {v}" for k, v in s["terminations"].items() if v)
            lines.append(
                f"| {t} | {name} | {s['target_reward_mean']:.3f} ± {s['target_reward_std']:.3f} | "
                f"{s['lift_reward_mean']:.3f} ± {s['lift_reward_std']:.3f} | "
                f"{s['on_target_ratio_mean']:.3f} ± {s['on_target_ratio_std']:.3f} | "
                f"{s['episode_length_mean']:.1f} | {term or '-'} |")
    if any(r["robustness"] for r in runs.values()):
        lines += ["", "## Robustness (target reward under disturbance, on each run's training path)", "",
                  "| magnitude | " + " | ".join(runs) + " |", "|---" * (1 + len(runs)) + "|"]
        mags = [e["magnitude"] for e in next(iter(runs.values()))["robustness"]]
        for i, m in enumerate(mags):
            cells = [f"{r['robustness'][i]['target_reward_mean']:.3f} ± {r['robustness'][i]['target_reward_std']:.3f}"
                     for r in runs.values()]
            lines.append(f"| {m:g} | " + " | ".join(cells) + " |")
    if result.get("over_seeds"):
        mags = [e["magnitude"] for e in next(iter(runs.values()))["robustness"]]
        lines += over_seeds_markdown(result["over_seeds"], trajs, mags)
    if result.get("videos") or result.get("video_skipped"):
        lines += ["", "## Videos", ""] + [f"- {v}" for v in result["videos"]]
        if result.get("video_skipped"):  # --video asked for, and no renderer or rendering failed
            lines += [""] * bool(result["videos"]) + [result["video_skipped"]]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def _group_label(group: dict) -> str:
    from cmsac_jax.sweep import settings_text

    text = settings_text(group["settings"])
    return group["sweep"] + (f", {text}" if text else "")


def over_seeds_markdown(groups: list[dict], trajectories: list[str], mags: list[float]) -> list[str]:
    """The over-seeds groups as the per-run tables are: path by path, then under disturbance."""
    def cell(g, key):
        mean, std = g["mean"].get(key), g["std"].get(key)
        return "-" if mean is None else f"{mean:.3f}" + ("" if std is None else f" ± {std:.3f}")

    lines = ["", "## Over seeds (mean ± sample std over seeds of each run's mean, best first by "
             f"{trajectories[0]}'s target reward)", "",
             "| trajectory | sweep, settings | seeds | target reward | lift reward | on-target ratio |", "|---|---|---|---|---|---|"]
    for t in trajectories:
        for g in groups:
            lines.append(f"| {t} | {_group_label(g)} | {', '.join(map(str, g['seeds']))} | "
                         + " | ".join(cell(g, f"{t}/{k}") for k in OVER_SEEDS) + " |")
    if mags:
        lines += ["", "Target reward under disturbance, over seeds:", "",
                  "| magnitude | " + " | ".join(map(_group_label, groups)) + " |", "|---" * (1 + len(groups)) + "|"]
        for m in mags:
            lines.append(f"| {m:g} | " + " | ".join(cell(g, _kicked(m)) for g in groups) + " |")
    return lines


def run_groups(result: dict) -> dict[str, str]:
    """{run: its over-seeds group's label, with its count of seeds as over_seeds.png gives it} (a run
    of no group stands for itself); empty when no two runs share a group, i.e. when there is nothing
    to pool."""
    group_of = {name: name for name in result["runs"]}
    grouped = {run: f"{_group_label(g)} ({len(g['seeds'])} seeds)" for g in result.get("over_seeds", [])
               for run in g["runs"]}
    alone = set(group_of) - set(grouped)
    group_of |= {run: f"{label} (over seeds)" if label in alone else label for run, label in grouped.items()}
    return group_of if len(set(group_of.values())) < len(group_of) else {}


def plot_results(result: dict, metrics: dict, out: str, phase_names: tuple[str, ...] = ()) -> list[str]:
    """The on-target histograms, the robustness curves and the learning curves of every run,
    and the over-seeds summary of every sweep. Runs of one over-seeds group (a sweep's setting
    over its seeds) are drawn as that group: its episodes pooled in one histogram, its runs in
    one colour, one legend entry each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    from cmsac_jax.figures import panel_grid, save_with_legends_below
    from cmsac_jax.runner import plot_learning_curves

    files = []
    runs = result["runs"]
    group_of = run_groups(result)
    members = {}  # legend name -> its runs: each run alone, or each group's runs together
    for name in runs:
        members.setdefault(group_of.get(name, name), []).append(name)
    # one colour per run or group in every figure, as the learning curves give them (in run order)
    colors = {label: f"C{i % 10}" for i, label in enumerate(members)}
    trajs = list(next(iter(runs.values()))["trajectories"])
    fig, axes = panel_grid(len(trajs), 4.2, 3.2)
    bins = np.linspace(0, 1, 21)
    for ax, t in zip(axes, trajs):
        # a group's episodes pooled, counted per run; several runs' or groups' bars side by side in each bin,
        # so that no bar hides another or blends into a colour of no legend entry
        ratios = [np.concatenate([runs[n]["trajectories"][t]["on_target_ratio"] for n in names])
                  for names in members.values()]
        ax.hist(ratios, bins=bins, weights=[np.full(len(r), 1 / len(names)) for r, names in zip(ratios, members.values())],
                color=[colors[label] for label in members], alpha=0.9,
                label=list(members))
        ax.set_title(f"{t}: on-target steps ratio", fontsize=9)
        ax.set_xlabel("on-target ratio")
        ax.set_ylabel("episodes" if len(members) == len(runs) else "episodes (a group's: per run)")
        if len(members) == len(runs):  # whole counts (a group's per-run counts may be fractions)
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    files.append(os.path.join(out, "on_target_hist.png"))
    save_with_legends_below(fig, axes, files[-1], vector=True)

    if any(r["robustness"] for r in runs.values()):
        fig, ax = plt.subplots(figsize=(5, 3.4))
        for label, names in members.items():
            for j, name in enumerate(names):
                r = runs[name]
                m = np.array([e["magnitude"] for e in r["robustness"]])
                mu = np.array([e["target_reward_mean"] for e in r["robustness"]])
                sd = np.array([e["target_reward_std"] for e in r["robustness"]])
                if len(names) == 1:  # a run alone: its mean and its band of one std over episodes
                    ax.plot(m, mu, marker="o", color=colors[label], label=f"{name} ({r['trained_on']})")
                    ax.fill_between(m, mu - sd, mu + sd, color=colors[label], alpha=0.2)
                else:  # a group's runs: one thin line each, in the group's colour (over_seeds.png has its mean)
                    ax.plot(m, mu, marker="o", ms=3, lw=0.9, alpha=0.75, color=colors[label],
                            label=f"{label} ({r['trained_on']})" if j == 0 else "_nolegend_")
        ax.set_xlabel("disturbance magnitude (N, std of the anchor force)")
        ax.set_ylabel("normalized target reward")
        alone = any(len(names) == 1 for names in members.values())
        ax.set_title("robustness: each run's mean over episodes" + (", band ±1 std" if alone else "")
                     + ("\nthin lines: a group's runs (their mean and spread: the over-seeds figure)" if len(members) < len(runs) else ""),
                     fontsize=9)
        files.append(os.path.join(out, "robustness.png"))
        save_with_legends_below(fig, [ax], files[-1], vector=True)

    if result.get("over_seeds"):
        mags = [e["magnitude"] for e in next(iter(runs.values()))["robustness"]]
        files.append(plot_over_seeds(result["over_seeds"], trajs, mags, os.path.join(out, "over_seeds.png"),
                                     [colors[group_of.get(g["runs"][0], g["runs"][0])] for g in result["over_seeds"]]))

    if any(metrics.values()):
        files.append(os.path.join(out, "learning_curves.png"))
        plot_learning_curves(metrics, files[-1], phase_names,
                             trained_on={name: r["trained_on"] for name, r in result["runs"].items()},
                             groups=group_of or None,
                             evaluated={name: r["step"] for name, r in result["runs"].items() if "step" in r})
    return files


def plot_over_seeds(groups: list[dict], trajectories: list[str], mags: list[float], path: str,
                    colors: Sequence[str] | None = None) -> str:
    """Each group's target reward per path (bars: mean, whiskers: sample std over seeds) and
    under disturbance (mean, band: sample std); colors: one per group (the other figures')."""
    import matplotlib.pyplot as plt

    from cmsac_jax.figures import save_with_legends_below

    fig, axes = plt.subplots(1, 2 if mags else 1, figsize=(10 if mags else 5, 3.6), squeeze=False)
    bars, curves = axes[0][0], axes[0][-1]  # without magnitudes (--disturbance ''), the bars alone
    width = 0.8 / len(groups)
    for i, g in enumerate(groups):
        color = colors[i] if colors else f"C{i % 10}"
        keys = [f"{t}/target_reward" for t in trajectories]
        mean = [g["mean"][k] for k in keys]
        std = [g["std"][k] or 0.0 for k in keys]
        bars.bar(np.arange(len(keys)) + (i - (len(groups) - 1) / 2) * width, mean, width, yerr=std, capsize=3,
                 color=color, label=f"{_group_label(g)} ({len(g['seeds'])} seeds)")
        if mags:
            m = np.array(sorted(mags))
            mu = np.array([g["mean"][_kicked(x)] for x in m])
            sd = np.array([g["std"][_kicked(x)] or 0.0 for x in m])
            curves.plot(m, mu, marker="o", color=color, label=_group_label(g))
            curves.fill_between(m, mu - sd, mu + sd, color=color, alpha=0.2)
    bars.set_xticks(np.arange(len(trajectories)), trajectories)
    bars.set_ylabel("normalized target reward")
    bars.set_title("per path: mean over seeds, whiskers ±1 sample std", fontsize=9)
    if mags:
        curves.set_xlabel("disturbance magnitude (N, std of the anchor force)")
        curves.set_ylabel("normalized target reward")
        curves.set_title("training path under disturbance:\nmean over seeds, band ±1 sample std", fontsize=9)
    save_with_legends_below(fig, axes[0], path, vector=True)
    return path


def write_video(env, video: dict, path: str, size: tuple[int, int] = (640, 480), fps: int = 50,
                length: int | None = None, caption: str | None = None) -> str:
    """Renders one copy's episode (a cell's "_video" arrays, (T, ...) each) at size (width,
    height), its first `length` steps only (the episode's own length: after it ends the copy
    stands frozen); raises RuntimeError with an install hint where GL is missing. caption: the
    first line of each frame's caption (run, path, checkpoint), whose second gives the time and
    that step's rewards (`caption_lines`; in a small video, only a short second line); None for
    plain frames."""
    import imageio.v2 as imageio

    from envs.rendering import render_arrays

    frames = render_arrays(env, video["qpos"][:length], video["arm_qpos"][:length], video["target"][:length],
                           height=size[1], width=size[0])
    if caption is not None:
        def captioned(t: int, frame: np.ndarray) -> np.ndarray:
            step = {k: video[k][t] for k in CAPTIONED}
            return draw_caption(frame, caption_lines(caption, t, env.dt, step), [short_caption(t, env.dt, step)])

        frames = [captioned(t, fr) for t, fr in enumerate(frames)]
    # imageio-ffmpeg starts ffmpeg with a Python preexec_fn (to keep Ctrl-C from it), which forks
    # this multithreaded JAX process the unsafe way (JAX warns of deadlocks); without it,
    # subprocess spawns ffmpeg directly, and Ctrl-C stops ffmpeg along with the evaluation.
    os.environ.setdefault("IMAGEIO_FFMPEG_NO_PREVENT_SIGINT", "1")
    with imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=8) as w:
        for fr in frames:
            w.append_data(fr)
    return path


def caption_lines(first: str, t: int, dt: float, step: dict) -> list[str]:
    """A frame's caption: `first`, then the time, the step's lift and target rewards and whether
    the ball is on the target (step: that step's CAPTIONED metrics)."""
    on = "   on target" if step["on_target"] > 0 else " " * 12  # monospaced: the box keeps its width
    return [first, f"t {(t + 1) * dt:5.2f} s   lift {float(step['r_lift']):.2f}   "
                   f"target {float(step['r_target']):.2f}{on}"]


def short_caption(t: int, dt: float, step: dict) -> str:
    """caption_lines' second line in a small video's width (about 30 letters)."""
    lift, target = (f"{float(step[k]):.2f}".replace("0.", ".", 1) for k in ("r_lift", "r_target"))
    return f"{(t + 1) * dt:.2f} s lift {lift} target {target}{' on' if step['on_target'] > 0 else '   '}"


def draw_caption(frame: np.ndarray, lines: list[str], short: list[str] | None = None) -> np.ndarray:
    """The frame with `lines` in white on a darkened box at its top left, sized to its height.
    Where they would not fit its width in letters of 8 pixels, `short` instead (if given), in
    letters down to 6 pixels."""
    from PIL import Image, ImageDraw

    height, width = frame.shape[:2]
    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image, "RGBA")
    pad, gap = max(2, height // 120), max(1, height // 240)

    def fitting(texts: list[str], smallest: int) -> int | None:  # the largest size that fits, if any
        for size in range(max(8, height // 30), smallest - 1, -1):
            if max(draw.textlength(line, font=_font(size)) for line in texts) <= width - 2 * pad:
                return size
        return None

    size = fitting(lines, 8)
    if size is None and short:
        lines, size = short, fitting(short, 6)
    font = _font(size or 6)  # wider than the frame even so: cut at its edge
    boxes = [draw.textbbox((0, 0), line, font=font) for line in lines]
    line_h = max(b[3] for b in boxes) + gap
    draw.rectangle((0, 0, max(b[2] for b in boxes) + 2 * pad, line_h * len(lines) + 2 * pad), fill=(0, 0, 0, 150))
    for i, line in enumerate(lines):
        draw.text((pad, pad + i * line_h), line, font=font, fill=(255, 255, 255, 255))
    return np.asarray(image)


@functools.lru_cache(maxsize=None)
def _font(size: int):
    """matplotlib's own monospaced font (every install has it), at `size` pixels."""
    from matplotlib import font_manager
    from PIL import ImageFont

    return ImageFont.truetype(font_manager.findfont("DejaVu Sans Mono"), size)


def main(argv=None) -> int:
    args = parse_args(argv)
    from cmsac_jax import interrupts

    interrupts.stop_on_sigterm()  # a SIGTERM stops as Ctrl-C does (at its next check): the incomplete folder is removed
    from cmsac_jax import gpu_graphs

    gpu_graphs.enable()  # before jax starts its backend: XLA reads the flags then
    try:
        if os.environ.get("MUJOCO_GL", "").strip().lower() == "egl" and egl_missing():  # before mujoco is imported
            raise EvalError(f"MUJOCO_GL=egl is set, but {NO_EGL}; or unset MUJOCO_GL (evaluate.py then evaluates "
                            "without videos)")
        trajectories, mags, video_size = validate_args(args)
        out = args.out or default_out(args.run, args.step)
        folders, sweeps = expand_runs(args.run)
        if os.path.exists(out):
            raise EvalError(existing_output(out, folders, args.step, None if args.out else args.run))
        from cmsac_jax.run_dir import uncreatable

        problem = uncreatable(out)
        if problem:
            raise EvalError(f"--out {out}: {problem}; choose another folder with --out")
        if args.step == "best":  # every run named at once, before any is loaded
            missing = [path for _, path in folders if not _saved_steps(path, best=True)]
            if missing:
                raise EvalError(
                    f"--step best: {', '.join(missing)} keep{'s' if len(missing) == 1 else ''} no best checkpoint "
                    "(best/ missing or empty): trained with train.keep_best=false or before train.py kept "
                    "one, or stopped before an evaluation after training began scored a number; leave --step "
                    "out for the latest checkpoints")
        if isinstance(args.step, int):  # every run named at once, before any is loaded
            lacking = [f"{path} has {', '.join(map(str, steps)) or 'none'}" for _, path in folders
                       if args.step not in (steps := _saved_steps(path))]
            if lacking:
                raise EvalError(f"--step {args.step}: no checkpoint at that step in {len(lacking)} of the "
                                f"{len(folders)} run(s): {'; '.join(lacking)}. Choose a step that every run has, "
                                "or leave --step out for each run's latest")
        if args.step is None:  # every run named at once, before any is loaded
            empty = [path for _, path in folders if not _saved_steps(path)]
            if empty:
                raise EvalError(
                    f"no finished checkpoint yet in {len(empty)} of the {len(folders)} run(s): {', '.join(empty)}. "
                    "A run that is training saves its first after train.checkpoint_every env steps (its "
                    "metrics.jsonl shows how far it is); one stopped before its first save has nothing to "
                    "evaluate: train it again, or --resume it")
        from cmsac_jax import compile_cache  # imports jax: after the refusals that need only the folders

        compile_cache.enable()
        runs = [load_run(path, args.step, name) for name, path in folders]
        say_steps(runs, args.step == "best")
        steps_of = {r.name: r.step for r in runs}
        for sweep in sweeps if args.step != "best" else ():  # each run's best is at a step of its own
            steps = {m["run"]: steps_of[m["run"]] for m in sweep["runs"]}
            if len(set(steps.values())) > 1:
                print(f"note: the runs of {sweep['sweep']} are at different steps "
                      f"({', '.join(f'{n} {s}' for n, s in steps.items())}); each is evaluated at its own latest "
                      "checkpoint (--step N picks one step for all)", file=sys.stderr)
        interrupts.raise_if_stopped()  # a SIGTERM while the runs loaded
    except EvalError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # before the output folder exists: nothing was written
        print(f"\nstopped ({interrupts.stop_signal()}) before the evaluation began; nothing was written",
              file=sys.stderr)
        return interrupts.exit_status()
    try:
        return run_evaluation(runs, trajectories, mags, args.episodes, out, video_size if args.video else None,
                              not args.no_progress, sweeps, args.video_plain)
    except KeyboardInterrupt:  # run_evaluation has removed its incomplete folder and said so
        return interrupts.exit_status()


def evaluation_over_seeds(sweep: dict, runs: dict, trajectories: list[str]) -> list[dict]:
    """A sweep's runs (or a study's, `studies`) that differ only in their seed, one group per
    setting of its other axes: the mean and sample std over seeds of each path's mean target
    reward, lift reward and on-target ratio, and of the target reward at each disturbance
    magnitude. Empty without a seed axis of two seeds or more."""
    from cmsac_jax.sweep import over_seeds
    from cmsac_jax.sweep_grid import find_seed_axis

    seed_axis = find_seed_axis(sweep["axes"])
    if seed_axis is None or len(sweep["axes"][seed_axis]) < 2:
        return []
    entries = []
    for member in sweep["runs"]:
        r = runs[member["run"]]
        final = {f"{t}/{k}": r["trajectories"][t][f"{k}_mean"] for t in trajectories for k in OVER_SEEDS}
        final |= {_kicked(e["magnitude"]): e["target_reward_mean"] for e in r["robustness"]}
        entries.append({"run": member["run"], "settings": member["settings"], "final": final})
    others = [a for a in sweep["axes"] if a != seed_axis]
    return [{"sweep": sweep["sweep"], **g} for g in over_seeds(entries, seed_axis, others, f"{trajectories[0]}/target_reward")]


OVER_SEEDS = ("target_reward", "lift_reward", "on_target_ratio")  # the per-path values summarized over seeds


def _kicked(magnitude: float) -> str:
    """The over-seeds key of the target reward at a disturbance magnitude."""
    return f"disturbance {float(magnitude)!r}/target_reward"


def evaluation_cells(trajectories: list[str], mags: list[float], trained_on: str) -> list[tuple[str, float]]:
    """One run's cells: every trajectory undisturbed, then its training path at every magnitude
    (the undisturbed one shared where both ask for it)."""
    cells = [(t, 0.0) for t in trajectories]
    return cells + [c for c in dict.fromkeys((trained_on, float(m)) for m in mags) if c not in cells]


def run_evaluation(runs: list[LoadedRun], trajectories, mags, episodes, out, video: tuple[int, int] | None,
                   progress=True, sweeps=(), plain_video=False) -> int:
    """video: the videos' (width, height), or None for none; plain_video: without their captions.
    sweeps: expand_runs' sweeps, whose runs that differ only in their seed are summarized over seeds."""
    os.makedirs(out)
    try:
        return _evaluate_into(out, runs, trajectories, mags, episodes, video, progress, sweeps, plain_video)
    except BaseException:  # Ctrl-C included: an incomplete folder would block the same command next time
        shutil.rmtree(out, ignore_errors=True)
        print(f"the evaluation stopped before it finished; removed its incomplete {out}", file=sys.stderr)
        raise


def _evaluate_into(out, runs, trajectories, mags, episodes, video, progress, sweeps, plain_video=False) -> int:
    from tqdm import tqdm

    import envs
    from cmsac_jax import interrupts
    from cmsac_jax.runner import read_metrics

    bar = tqdm(total=len(runs), desc="evaluating", file=sys.stderr, disable=not progress)
    result = {"episodes": episodes, "seed": EVAL_SEED, "runs": {}, "videos": []}
    video_note = None
    no_renderer = bool(video and GL_PROBLEM)
    if no_renderer:
        video_note = f"videos skipped (the evaluation itself is complete): {GL_PROBLEM}"
        print(f"note: --video: {GL_PROBLEM}; evaluating without videos", file=sys.stderr)
        video = None
    programs = {}  # runs with the same env and networks share one program

    stems = file_names([run.name for run in runs])  # the videos' file names

    for run, stem in zip(runs, stems):
        interrupts.raise_if_stopped()  # a SIGTERM: the stop comes between runs
        trained_on = run.cfg.env.trajectory
        cells = evaluation_cells(trajectories, mags, trained_on)
        key = (run.program_key, tuple(cells))
        if key not in programs:
            env = envs.from_config(run.cfg.env, tuple(dict.fromkeys(t for t, _ in cells)))
            policy = lambda params, obs, _key, policy=run.policy: policy(params, obs)  # deterministic
            shown = tuple(range(len(trajectories))) if video else ()  # each path's first episode
            programs[key] = env, evaluation_program(env, policy, episodes, cells, shown)
        env, evaluate_run = programs[key]
        bar.set_postfix_str(run.name)
        per = evaluate_run(run.actor)
        entry = {"path": run.path, "step": run.step, "algo": run.cfg.algo.name, "trained_on": trained_on,
                 "trajectories": {t: summarize(per[i]) for i, t in enumerate(trajectories)}, "robustness": []}
        if run.best is not None:  # --step best: what chose it
            entry["best"] = run.best
        for m in mags:
            tr = per[cells.index((trained_on, float(m)))]["target_reward"]
            entry["robustness"].append({"magnitude": m, "target_reward_mean": float(np.mean(tr)),
                                        "target_reward_std": float(np.std(tr))})
        for i, t in enumerate(trajectories if video and video_note is None else ()):
            interrupts.raise_if_stopped()
            try:
                path = os.path.join(out, f"{stem}-{t}.mp4")
                actor = "best/ actor of env step" if run.best is not None else "env step"
                caption = None if plain_video else f"{run.name}   {t}   {actor} {run.step:,}"
                write_video(env, per[i]["_video"], path, video, length=int(per[i]["length"][0]), caption=caption)
                result["videos"].append(os.path.basename(path))
            except (RuntimeError, ImportError) as e:
                video_note = f"videos skipped (the evaluation itself is complete): {e}"
                print(video_note, file=sys.stderr)
                break
        result["runs"][run.name] = entry
        bar.update(1)
    bar.close()
    interrupts.raise_if_stopped()  # a SIGTERM during the last run: stopped as well, not written
    if video_note:
        result["video_skipped"] = video_note
    for sweep in sweeps:  # a sweep's run is told from its neighbours by its grid point
        for member in sweep["runs"]:
            result["runs"][member["run"]]["settings"] = member["settings"]
    groups = [g for sweep in studies(sweeps) for g in evaluation_over_seeds(sweep, result["runs"], trajectories)]
    if groups:
        result["over_seeds"] = groups
    with open(os.path.join(out, "eval.json"), "w") as f:
        json.dump(result, f, indent=2)
    write_markdown(result, os.path.join(out, "eval.md"))
    metrics = {r.name: read_metrics(os.path.join(r.path, "metrics.jsonl")) for r in runs}
    env_names = {r.cfg.env.name for r in runs}
    plot_results(result, metrics, out, envs.phase_names(env_names.pop()) if len(env_names) == 1 else ())
    print(f"wrote {out}/eval.json and eval.md ({len(programs)} evaluation program{'s' * (len(programs) != 1)} "
          f"for {len(runs)} run{'s' * (len(runs) != 1)}: runs with the same env and networks share one)")
    if video_note:
        why = "this machine cannot render offscreen" if no_renderer else "rendering failed"
        print(f"  no videos: {why} (why: eval.md's Videos, and above)")
    for name, r in result["runs"].items():
        for t, s in r["trajectories"].items():
            print(f"  {name} {t}: target {s['target_reward_mean']:.3f} ± {s['target_reward_std']:.3f}, "
                  f"lift {s['lift_reward_mean']:.3f}, on-target {s['on_target_ratio_mean']:.3f}")
    return 0


if __name__ == "__main__":
    code = main()
    if code in (130, 143):
        # Ctrl-C (or SIGTERM). A stop while the evaluation program compiles or runs leaves XLA at work in
        # its thread (interrupts.wait_for), and Python's teardown beside a compile cut short or still
        # going crashed at times: a segfault (exit 139) in 2 of 8 stops on a 2-core CPU through
        # sys.exit, 0 of 8 this way (docs/bench/cpu-2026-12-21-s35/eval_ctrl_c.sh). Nothing is left to
        # write or close here: the incomplete folder is removed and the message printed.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)
