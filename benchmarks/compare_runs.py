r"""Learning curves of runs side by side, to check that a speed change did not change learning.

Reads each run's metrics.jsonl (a run folder, or the file itself) and prints, per run: the env
step where J_lift first reached its threshold d, the share of phase-1 updates after
--after-steps, and the mean of the last --last in-training evaluations (never the untrained one
at step 0, which counts only in a run that has no other), with the target reward on each path of
train.eval_trajectories for a run that has them; with --plot, the eval
lift and target rewards and J_lift against env steps.

  python benchmarks/compare_runs.py "before=docs/bench/h100-2026-12-14/paper_run_before_metrics.jsonl" \
      "after=docs/bench/h100-2026-12-14/paper_run_after_metrics.jsonl" --plot docs/img/paper_h100_before_after.png

A NAME may stand for a group of runs, such as a sweep's seeds: its PATH is a comma-separated list
or a glob (quoted, so that Python expands it). A group prints each run's summary and the mean and
standard deviation over its runs; its plot is the mean over its runs, in a band from their lowest
to their highest value at each evaluation. With --tests, each later group of several runs is
tested against the first (Welch's t and Mann-Whitney's U, two-sided, on each per-run mean).

  python benchmarks/compare_runs.py "C-MSAC=runs/seeds/run-00[0-3]" "MSAC=runs/seeds/run-00[4-7]" --plot curves.png
"""

from __future__ import annotations

import glob
import json
import os
import re
import sys
import textwrap

import numpy as np

import cli

EVAL_KEYS = ("eval/target_reward", "eval/lift_reward", "eval/on_target_ratio", "eval/episode_length")


def read(path: str) -> list[dict]:
    if os.path.isdir(path):
        path = os.path.join(path, "metrics.jsonl")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def _is_run(path: str) -> bool:
    return path.endswith(".jsonl") and os.path.isfile(path) or os.path.isfile(os.path.join(path, "metrics.jsonl"))


def _split_name(item: str) -> tuple[str, str, str]:
    """NAME=PATH split at the first '=' after which a run's path (or a glob) begins, so that a name
    may hold '=' ("lr=3e-4=runs/a"); at the first '=' when none does (whose error then names it)."""
    for i, c in enumerate(item):
        first = item[i + 1:].split(",")[0]
        if c == "=" and (os.path.exists(first) or glob.has_magic(first) and glob.glob(first)):
            return item[:i], "=", item[i + 1:]
    return item.partition("=")


def expand(spec: str) -> list[str]:
    """A PATH argument (comma-separated, each a path or a glob) -> the run paths it names, in order,
    each once. A glob keeps only what is a run (a folder with metrics.jsonl, or a .jsonl file), so
    that `sweep/*` skips the sweep's own files; a path named outright must be a run."""
    paths = []
    for part in spec.split(","):
        if os.path.exists(part) or not glob.has_magic(part):
            if not _is_run(part):
                inside = os.path.join(part, "run-*")
                hint = f"; for the runs of a sweep, give the glob '{inside}'" if any(map(_is_run, glob.glob(inside))) else ""
                raise SystemExit(f"error: {part!r}: not a run folder (with metrics.jsonl) or a metrics .jsonl file{hint}")
            matches = [part]
        else:
            matches = [m for m in sorted(glob.glob(part)) if _is_run(m)]
            if not matches:
                raise SystemExit(f"error: {part!r} matches no run folder (with metrics.jsonl) or metrics .jsonl file")
        paths += [m for m in matches if m not in paths]
    return paths


def evaluations(rows: list[dict]) -> list[dict]:
    """One row per evaluation (every metrics line repeats the latest one), in step order."""
    by_step = {r["eval/env_steps"]: r for r in rows if "eval/env_steps" in r}
    return [by_step[s] for s in sorted(by_step)]


def summary(rows: list[dict], last: int, after_steps: float) -> dict:
    crossed = [r["env_steps"] for r in rows
               if r.get("J/phase0") is not None and r["J/phase0"] >= r.get("threshold/phase0", np.inf)]
    late = [r["phase_fraction/phase1"] for r in rows
            if r["env_steps"] > after_steps and r.get("phase_fraction/phase1") is not None]
    evals = evaluations(rows)
    # the untrained policy's evaluation at step 0 is no part of where training ended (unless it is all there is)
    tail = ([r for r in evals if r["eval/env_steps"] > 0] or evals)[-last:]
    out = {"J_lift_reaches_d_at": crossed[0] if crossed else None,
           "phase1_share_after": float(np.mean(late)) if late else None,
           "evaluations_averaged": len(tail)}  # fewer than --last when the run has fewer evaluations
    out.update({f"last{last}_mean/{k}": float(np.mean([r[k] for r in tail])) for k in EVAL_KEYS})
    # a run evaluated on other paths as well (train.eval_trajectories): their target reward too
    paths = sorted({k for r in tail for k in r if re.fullmatch(r"eval/[^/]+/target_reward", k)})
    out.update({f"last{last}_mean/{k}": float(np.mean([r[k] for r in tail if k in r])) for k in paths})
    return out


def group_summary(members: list[dict]) -> dict:
    """Mean and sample standard deviation over a group's per-run summaries; how many runs reached d."""
    reached = [m["J_lift_reaches_d_at"] for m in members if m["J_lift_reaches_d_at"] is not None]
    out = {"runs": len(members), "runs_reaching_d": len(reached),
           "J_lift_reaches_d_at_mean": float(np.mean(reached)) if reached else None,
           "evaluations_averaged": min(m["evaluations_averaged"] for m in members)}
    for k in dict.fromkeys(k for m in members for k in m):
        values = [m[k] for m in members if m.get(k) is not None]
        if k not in ("J_lift_reaches_d_at", "evaluations_averaged") and values:
            out[f"{k} mean"] = float(np.mean(values))
            out[f"{k} std"] = float(np.std(values, ddof=1)) if len(values) > 1 else None  # sample std
    return out


def group_tests(members: dict[str, list[dict]]) -> list[dict]:
    """Each later group against the first, on every per-run last-N mean (`summary`'s keys): the
    two groups' means, Welch's t and Mann-Whitney's U, both two-sided. Groups of one run and keys
    a run lacks are left out."""
    from scipy import stats

    (first, a_runs), *others = [(n, m) for n, m in members.items() if len(m) > 1] or [(None, [])]
    out = []
    for other, b_runs in others:
        for key in dict.fromkeys(k for m in a_runs + b_runs for k in m if k.startswith("last")):
            a, b = [m.get(key) for m in a_runs], [m.get(key) for m in b_runs]
            if None in a or None in b:
                continue
            u = stats.mannwhitneyu(b, a)
            if np.ptp(a) == 0 and np.ptp(b) == 0:  # no spread in either group (every episode 500 steps long)
                welch = None, None  # Welch's t is undefined there: scipy warns and gives nan, or inf
            else:
                t = stats.ttest_ind(b, a, equal_var=False)  # signed: the later group's
                welch = float(t.statistic), float(t.pvalue)
            out.append({"key": key, "a": first, "b": other, "mean_a": float(np.mean(a)), "mean_b": float(np.mean(b)),
                        "welch_t": welch[0], "welch_p": welch[1], "mann_whitney_u": float(u.statistic),
                        "mann_whitney_p": float(u.pvalue)})
    return out


def _curve(name: str, group: list[list[dict]], x_of, y_of, said: set,
           what: str = "evaluation") -> tuple[np.ndarray, np.ndarray]:
    """The x values that every run of a group has, and the runs' y values there, (runs, points).
    Says so when a run has points beyond them (a run cut short shortens its whole group), once
    per message (`said`: those given so far; panels of one group share their steps), naming
    `what` the points are (the evaluations, or the chunks' J_lift estimates)."""
    per_run = [{x_of(r): y_of(r) for r in rows} for rows in group]
    xs = sorted(set.intersection(*(set(d) for d in per_run)))
    if not xs:
        raise SystemExit(f"error: {name}: its runs share no evaluation step; compare them one by one")
    note = (f"warning: {name}: the plot keeps the {len(xs)} {what} steps that all its runs have "
            f"(its longest run has {max(len(d) for d in per_run)})")
    if any(len(d) > len(xs) for d in per_run) and note not in said:
        said.add(note)
        print(note, file=sys.stderr)
    return np.asarray(xs), np.asarray([[d[x] for x in xs] for d in per_run])


TITLE_WIDTH = 95  # characters of the suptitle that the 10-inch figure holds on one line
J_LIFT = r"$J_{\mathrm{lift}}$"  # the lift phase's constraint estimate, as mathtext in the figure


def plot(runs: dict[str, list[list[dict]]], path: str, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.ticker import EngFormatter, MaxNLocator

    from cmsac_jax.figures import panel_grid, save_with_legends_below

    fig, axes = panel_grid(3, 5.0, 3.6)  # two a row, 10 inches wide: a paper's page (one row was 13)
    threshold, said = None, set()
    for i, (name, group) in enumerate(runs.items()):
        color = f"C{i % 10}"  # one per group in every panel, whichever panels it is drawn in
        evals = [evaluations(rows) for rows in group]
        js = [[r for r in rows if r.get("J/phase0") is not None and r["env_steps"] > 0] for rows in group]
        panels = [(axes[0], evals, "eval/env_steps", "eval/lift_reward", "evaluation"),
                  (axes[1], evals, "eval/env_steps", "eval/target_reward", "evaluation"),
                  (axes[2], js, "env_steps", "J/phase0", "J_lift estimate")]
        label = name if len(group) == 1 else f"{name} ({len(group)} runs)"
        constrained = all(any("threshold/phase0" in r for r in rows) for rows in group)
        if not constrained:  # MSAC: its one critic set estimates no phase's return, so no J_lift (as train.py's figure)
            panels = panels[:2]
            axes[2].plot([], [], color=color, label=f"{label}: no {J_LIFT} (no constraint phases)")
        for ax, rows, xk, yk, what in panels:
            x, y = _curve(name, rows, lambda r: r[xk], lambda r: r[yk], said, what)
            ax.plot(x, y.mean(axis=0), marker="o" if len(x) == 1 else None, color=color, label=label)
            if len(group) > 1:
                ax.fill_between(x, y.min(axis=0), y.max(axis=0), color=color, alpha=0.2, lw=0)
        if constrained:
            threshold = group[0][-1].get("threshold/phase0", threshold)
    if threshold is not None:
        axes[2].axhline(threshold, color="k", ls="--", lw=1, label="$d$ (the lift phase's threshold)")
    for ax, t in zip(axes, ["eval lift reward (normalized)", "eval target reward (normalized)", f"{J_LIFT} estimate"]):
        ax.set_title(t)
        ax.set_xlabel("env steps")
        ax.xaxis.set_major_formatter(EngFormatter(sep=""))  # 250k, 22.5M, for a smoke run as for a paper one
        ax.xaxis.set_major_locator(MaxNLocator(nbins=5))
        ax.grid(alpha=0.3)
    if any(len(group) > 1 for group in runs.values()):
        title += " (a group: mean of its runs, band: their min to max)"
    fig.suptitle("\n".join(textwrap.wrap(title, TITLE_WIDTH)))  # a long one on lines the figure holds
    save_with_legends_below(fig, [axes[2]], path, dpi=90)


def main(argv=None):
    ap = cli.parser(__doc__)
    ap.add_argument("runs", nargs="+", help="NAME=PATH: a run folder or its metrics.jsonl; for a group of runs, "
                    "PATH,PATH,... or a quoted glob")
    ap.add_argument("--last", type=int, default=5, help="evaluations averaged at the end")
    ap.add_argument("--after-steps", type=float, default=12e6, help="phase-1 share counted after this step")
    ap.add_argument("--plot", default=None, metavar="PNG", help="draw each group's mean curve and min-max band here")
    ap.add_argument("--title", default="learning curves", help="the plot's title")
    ap.add_argument("--tests", action="store_true", help="each later group of several runs against the first: "
                    "Welch's t and Mann-Whitney's U (two-sided) on every per-run last-N mean")
    args = ap.parse_args(argv)
    if args.last < 1:
        raise SystemExit(f"error: --last {args.last}: must be at least 1 (the number of evaluations averaged at the end)")
    if args.plot and not os.path.isdir(os.path.dirname(os.path.abspath(args.plot))):
        raise SystemExit(f"error: --plot {args.plot}: its folder does not exist; create it or choose another path")
    if args.plot and os.path.exists(args.plot):
        raise SystemExit(f"error: --plot {args.plot}: it exists and is never overwritten; choose another path, or delete it")
    paths = {}
    for item in args.runs:
        name, sep, spec = _split_name(item)
        if not sep:
            raise SystemExit(f"error: {item!r}: expected NAME=PATH (or NAME=PATH,PATH,... or NAME='GLOB' for a group)")
        if name in paths:
            raise SystemExit(f"error: {item!r}: the name {name!r} is given twice; give each group one NAME=, with its runs "
                             f"as PATH,PATH,... or a quoted glob")
        paths[name] = expand(spec)
    if args.tests and sum(len(g) > 1 for g in paths.values()) < 2:
        raise SystemExit("error: --tests compares groups of several runs: give at least two NAME=PATH,PATH,... (or "
                         f"NAME='GLOB') of two runs or more each; got {', '.join(f'{n} ({len(g)})' for n, g in paths.items())}")
    runs = {name: [read(p) for p in group] for name, group in paths.items()}
    members = {name: [summary(rows, args.last, args.after_steps) for rows in group] for name, group in runs.items()}
    for name, group in members.items():
        if len(group) == 1:
            print(name, json.dumps(group[0], indent=2))
            continue
        for path, m in zip(paths[name], group):
            print(f"{name}: {path}", json.dumps(m))
        print(f"{name} ({len(group)} runs)", json.dumps(group_summary(group), indent=2))
    for t in group_tests(members) if args.tests else ():
        welch = ("Welch: no spread in either group" if t["welch_t"] is None
                 else f"Welch t={t['welch_t']:.2f} p={t['welch_p']:.3g}")
        print(f"{t['key']}: {t['b']} {t['mean_b']:.3f} vs {t['a']} {t['mean_a']:.3f}: {welch}; "
              f"Mann-Whitney U={t['mann_whitney_u']:.0f} p={t['mann_whitney_p']:.3g}")
    if args.plot:
        plot(runs, args.plot, args.title)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    cli.run(main)
