"""Hyperparameter and seed sweeps as one vmapped program.

`sweep.axes` maps keys to value lists; the axes combine as a grid. Keys whose values are traced
(seeds and the hyperparameters that `Hyperparams` carries) run in the same compiled program,
vmapped over a leading run axis. A key that changes array shapes or the program's structure is
refused by name before anything is built, with one exception: `algo.name`, because comparing
C-MSAC with MSAC is the paper's main experiment. Its values have different critic sets, so each
algorithm's grid points form one vmapped program of their own (`<out>/program-<algo>/`, which
holds that program's full checkpoints), run one after the other; every grid point still gets
its `run-NNN/` folder and one line in `sweep.json`.
"""

from __future__ import annotations

import dataclasses
import json
import os
import sys
from typing import Any, Mapping

import jax
import numpy as np

from cmsac_jax import config as config_lib
from cmsac_jax import parallel, sweep_grid
from cmsac_jax.config import ConfigError
from cmsac_jax.run_dir import write_whole
from cmsac_jax.runner import RunResult, abstract_state, score_key, train_runs
from cmsac_jax.sweep_grid import find_seed_axis, grid
from cmsac_jax.training import check_backend

# --------------------------------------------------------------------------- memory planning

_HINTS = {"buffer": "train.buffer_capacity", "replay": "train.buffer_capacity", "env": "train.num_envs"}


def _bytes(tree: Any) -> int:
    return int(sum(np.prod(x.shape) * np.dtype(x.dtype).itemsize for x in jax.tree.leaves(tree)))


def memory_terms(abstract_state: Any) -> dict[str, int]:
    """Bytes per top-level field of the (possibly stacked) training state."""
    if dataclasses.is_dataclass(abstract_state):
        return {f.name: _bytes(getattr(abstract_state, f.name)) for f in dataclasses.fields(abstract_state)}
    if isinstance(abstract_state, Mapping):
        return {k: _bytes(v) for k, v in abstract_state.items()}
    return {"state": _bytes(abstract_state)}


def device_memory_bytes() -> int | None:
    dev = jax.devices()[0]
    try:
        stats = dev.memory_stats()
    except Exception:
        stats = None
    if stats and stats.get("bytes_limit"):
        return int(stats["bytes_limit"])
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError):
        return None


def _gib(n: float) -> str:
    return f"{n / 2**30:.2f} GiB"


# The compiled chunk needs room beside the state it updates in place (batches, activations,
# the env step's temporaries): plan for the state twice over.
HEADROOM = 2.0


def plan_memory(abstract_state: Any, num_runs: int, available: int | None = None, log=print) -> None:
    """Says how much device memory the run(s) need and refuses what cannot fit."""
    terms = memory_terms(abstract_state)
    total = sum(terms.values())
    need = total * HEADROOM
    available = device_memory_bytes() if available is None else available
    parts = ", ".join(f"{k} {_gib(v)}" for k, v in sorted(terms.items(), key=lambda kv: -kv[1]) if v)
    log(f"memory plan: {num_runs} run(s), state {_gib(total)} ({parts}); "
        f"with headroom x{HEADROOM:g}: {_gib(need)} of {_gib(available) if available else 'unknown'} available")
    if available is not None and need > available:
        big = max(terms, key=terms.get)
        hint = next((v for k, v in _HINTS.items() if k in big.lower()), None)
        raise ConfigError(
            f"the run needs about {_gib(need)} of device memory but {_gib(available)} is available; "
            f"the biggest term is {big} ({_gib(terms[big])} for {num_runs} run(s))"
            + (f": lower {hint} or sweep fewer grid points" if hint else ": sweep fewer grid points")
        )


# --------------------------------------------------------------------------- the sweep


def train_sweep(cfg, env, out, make_trainer, hyperparams_from_config, resume=False, aliases=None,
                progress=True, plot=True) -> RunResult:
    from cmsac_jax.run_dir import check_resume_config, prepare_run_dir

    points = grid(cfg)
    run_outs = [os.path.join(out, f"run-{i:03d}") for i in range(len(points))]
    groups = sweep_grid.programs(cfg, points)
    several = len(groups) > 1
    prepare_run_dir(out, resume)
    if resume:  # before the sweep's own config.yaml is written again
        check_resume_config(out, sweep_grid.root_config(cfg, groups))
    programs = [(base, idx, os.path.join(out, "program-" + "-".join(map(str, values))) if several else out)
                for values, idx, base in groups]
    # every program's backend, device layout and memory plan before anything is written or
    # trained: a program that cannot run or fit is refused before the folder exists and before
    # another program has trained
    for base, idx, program_out in programs:
        check_backend(base)
        parallel.mesh_shape(base.train, jax.device_count(), len(idx))
        plan_memory(abstract_state(base, [points[i][1] for i in idx], env, make_trainer, hyperparams_from_config),
                    len(idx), log=(lambda line, where=program_out: print(f"{where}: {line}")) if several else print)
    # several programs: the sweep's own config.yaml (a fresh sweep's before anything trains; a
    # resumed one's once a program has steps left, so a finished sweep rewrites no file)
    write_root = lambda: _write_if_changed(os.path.join(out, "config.yaml"), config_lib.dump(cfg))
    if several:
        os.makedirs(out, exist_ok=True)
        if not resume:
            write_root()
    runs, result = [None] * len(points), None
    for base, idx, program_out in programs:
        if several:  # its compile lines follow
            print(f"{program_out}: {len(idx)} runs of {base.algo.name} in one program", file=sys.stderr)
        # a program's folder is a run once it holds its config.yaml (written before anything else)
        started = not several or os.path.isfile(os.path.join(program_out, "config.yaml"))
        result = train_runs(
            base, [points[i][1] for i in idx], env, program_out, [run_outs[i] for i in idx], make_trainer,
            hyperparams_from_config, batched=True, resume=resume and started,
            aliases=aliases, progress=progress, plot=plot, on_train=write_root if several and resume else None,
        )
        for i, r in zip(idx, result.runs):
            runs[i] = r
    entries = []
    for (settings, _), run in zip(points, runs):
        final = run.rows[-1]
        entries.append({"run": os.path.basename(run.out), "settings": settings,
                        "final": {k: v for k, v in final.items() if k.startswith(("eval/", "J/"))}})
    key = score_key(runs[0].rows[-1])
    entries.sort(key=lambda e: -(e["final"].get(key) if e["final"].get(key) is not None else -np.inf))
    summary = {"num_runs": len(points), "programs": len(groups), "axes": {k: list(v) for k, v in cfg.sweep.axes.items()},
               "sorted_by": key, "runs": entries}
    seed_axis = find_seed_axis(summary["axes"])
    if seed_axis is not None and len(summary["axes"][seed_axis]) > 1:
        summary["over_seeds"] = over_seeds(entries, seed_axis, [a for a in summary["axes"] if a != seed_axis], key)
    changed = _write_if_changed(os.path.join(out, "sweep.json"), json.dumps(summary, indent=2))
    _write_if_changed(os.path.join(out, "sweep.md"), sweep_markdown(summary))
    curves = os.path.join(out, "learning_curves.png")
    if plot and (changed or not os.path.isfile(curves)):  # a resume with nothing to do draws nothing again
        plot_sweep(summary, runs, curves, tuple(getattr(env, "phase_names", ())))
    return RunResult(out=out, runs=runs, summary={"final": entries[0]["final"], "sweep": summary},
                     state=None if several else result.state)


def _write_if_changed(path: str, text: str) -> bool:
    """Writes `text` to `path` unless the file holds it already (a resume with nothing to do
    rewrites no file); whether it wrote."""
    try:
        with open(path) as f:
            if f.read() == text:
                return False
    except OSError:
        pass
    write_whole(path, text)
    return True


def settings_text(settings: Mapping[str, Any]) -> str:
    """A grid point's settings as a label: "algo.name=msac, algo.tau=0.01" (lists as JSON)."""
    return ", ".join(f"{a}={json.dumps(v) if isinstance(v, list) else v}" for a, v in settings.items())


def plot_sweep(summary: dict, runs: list, path: str, phase_names: tuple[str, ...] = ()) -> None:
    """Every run's learning curves in one figure; a sweep over seeds draws each group of runs
    that differ only in their seed as one colour and one legend entry ("algo.name=msac (4 seeds)")."""
    from cmsac_jax.runner import plot_learning_curves

    names = [os.path.basename(r.out) for r in runs]
    groups = {}
    for g in summary.get("over_seeds", []):
        label = settings_text(g["settings"])
        groups |= {run: f"{label} ({len(g['seeds'])} seeds)" if label else f"{len(g['seeds'])} seeds" for run in g["runs"]}
    plot_learning_curves({n: r.rows for n, r in zip(names, runs)}, path, phase_names,
                         trained_on={n: r.cfg.env.trajectory for n, r in zip(names, runs)}, groups=groups or None)


def _mean_and_std(values) -> tuple[float, float | None]:
    """The mean and the sample standard deviation of a few runs' values (None below two)."""
    return float(np.mean(values)), float(np.std(values, ddof=1)) if len(values) > 1 else None


def over_seeds(entries: list[dict], seed_axis: str, axes: list[str], key: str) -> list[dict]:
    """The runs that differ only in their seed, as one group per setting of the other axes: for
    every final value, how many seeds have it (`n`), their mean and their sample standard
    deviation (None below two seeds); best mean of `key` first."""
    groups: dict[str, list[dict]] = {}
    for e in entries:  # settings may be lists (msac_weights): the group's key is their JSON
        groups.setdefault(json.dumps([e["settings"][a] for a in axes]), []).append(e)
    out = []
    for members in groups.values():
        values: dict[str, list] = {}
        for e in members:
            for k, v in e["final"].items():
                if v is not None:
                    values.setdefault(k, []).append(v)
        stats = {k: _mean_and_std(v) for k, v in sorted(values.items())}
        out.append({"settings": {a: members[0]["settings"][a] for a in axes},
                    "runs": sorted(e["run"] for e in members),
                    "seeds": sorted(e["settings"][seed_axis] for e in members),
                    "n": {k: len(v) for k, v in sorted(values.items())},
                    "mean": {k: m for k, (m, _) in stats.items()},
                    "std": {k: sd for k, (_, sd) in stats.items()}})
    out.sort(key=lambda g: -g["mean"].get(key, -np.inf))
    return out


# the sweep tables' first columns after the ranking key; eval/env_steps is the same for every run
_FIRST_COLUMNS = ("eval/lift_reward", "eval/on_target_ratio", "eval/episode_length", "J/phase0", "J/phase1")


def sweep_markdown(summary: dict) -> str:
    axes = list(summary["axes"])
    key = summary["sorted_by"]
    present = {k for e in summary["runs"] for k in e["final"]} - {key, "eval/env_steps"}
    # the ranking key on each evaluation variant (train.eval_trajectories: eval/<path>/target_reward)
    variants = sorted(k for k in present if key.startswith("eval/") and k.count("/") == 2
                      and k.endswith("/" + key[len("eval/"):]))
    present = {k for k in present if not (k.startswith("eval/") and k.count("/") >= 2)}  # variants' other numbers
    cols = [key] + variants + ([k for k in _FIRST_COLUMNS if k in present]
                               + sorted(present - set(_FIRST_COLUMNS)))[:6]
    lines = [f"# Sweep: {summary['num_runs']} runs, best first by `{summary['sorted_by']}`", "",
             "| run | " + " | ".join(axes) + " | " + " | ".join(cols) + " |",
             "|---" * (1 + len(axes) + len(cols)) + "|"]
    for e in summary["runs"]:
        vals = [str(e["settings"][a]) for a in axes]
        nums = [("-" if e["final"].get(c) is None else f"{e['final'][c]:.4g}") for c in cols]
        lines.append(f"| {e['run']} | " + " | ".join(vals) + " | " + " | ".join(nums) + " |")
    if summary.get("over_seeds"):
        groups = summary["over_seeds"]
        others = list(groups[0]["settings"])
        lines += ["", "## Over seeds: the final values' mean ± sample std over seeds, best mean first", "",
                  "| " + " | ".join(others + ["seeds"] + cols) + " |", "|---" * (len(others) + 1 + len(cols)) + "|"]
        for g in groups:
            cells = []
            for c in cols:
                if c not in g["mean"]:
                    cells.append("-")
                elif g["std"][c] is None:  # one seed has it: no spread to give
                    cells.append(f"{g['mean'][c]:.4g} (1 seed)")
                else:
                    cells.append(f"{g['mean'][c]:.4g} ± {g['std'][c]:.2g}")
            seeds = ", ".join(map(str, g["seeds"]))
            lines.append("| " + " | ".join([str(g["settings"][a]) for a in others] + [seeds] + cells) + " |")
    return "\n".join(lines) + "\n"
