"""Learning curves of runs side by side, to check that a speed change did not change learning.

Reads each run's metrics.jsonl (a run folder, or the file itself) and prints, per run: the env
step where J_lift first reached its threshold d, the share of phase-1 updates after
--after-steps, and the mean of the last --last in-training evaluations; with --plot, the eval
lift and target rewards and J_lift against env steps.

  python benchmarks/compare_runs.py "before=docs/bench/h100-2026-12-14/paper_run_before_metrics.jsonl" \
      "after=docs/bench/h100-2026-12-14/paper_run_after_metrics.jsonl" --plot docs/img/paper_h100_before_after.png
"""

from __future__ import annotations

import argparse
import json
import os

import numpy as np

EVAL_KEYS = ("eval/target_reward", "eval/lift_reward", "eval/on_target_ratio", "eval/episode_length")


def read(path: str) -> list[dict]:
    if os.path.isdir(path):
        path = os.path.join(path, "metrics.jsonl")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def evaluations(rows: list[dict]) -> list[dict]:
    """One row per evaluation (every metrics line repeats the latest one), in step order."""
    by_step = {r["eval/env_steps"]: r for r in rows if "eval/env_steps" in r}
    return [by_step[s] for s in sorted(by_step)]


def summary(rows: list[dict], last: int, after_steps: float) -> dict:
    crossed = [r["env_steps"] for r in rows
               if r.get("J/phase0") is not None and r["J/phase0"] >= r.get("threshold/phase0", np.inf)]
    late = [r["phase_fraction/phase1"] for r in rows
            if r["env_steps"] > after_steps and r.get("phase_fraction/phase1") is not None]
    tail = evaluations(rows)[-last:]
    out = {"J_lift_reaches_d_at": crossed[0] if crossed else None,
           "phase1_share_after": float(np.mean(late)) if late else None}
    out.update({f"last{last}_mean/{k}": float(np.mean([r[k] for r in tail])) for k in EVAL_KEYS})
    return out


def plot(runs: dict[str, list[dict]], path: str, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    threshold = None
    for name, rows in runs.items():
        ev = evaluations(rows)
        x = [r["eval/env_steps"] / 1e6 for r in ev]
        axes[0].plot(x, [r["eval/lift_reward"] for r in ev], label=name)
        axes[1].plot(x, [r["eval/target_reward"] for r in ev], label=name)
        j = [r for r in rows if r.get("J/phase0") is not None and r["env_steps"] > 0]
        axes[2].plot([r["env_steps"] / 1e6 for r in j], [r["J/phase0"] for r in j], label=name)
        threshold = rows[-1].get("threshold/phase0", threshold)
    if threshold is not None:
        axes[2].axhline(threshold, color="k", ls="--", lw=1, label="d (r0 threshold)")
    for ax, t in zip(axes, ["eval lift reward (normalized)", "eval target reward (normalized)", "J_lift estimate"]):
        ax.set_title(t)
        ax.set_xlabel("env steps (M)")
        ax.grid(alpha=0.3)
    axes[2].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+", help="NAME=PATH (a run folder or its metrics.jsonl)")
    ap.add_argument("--last", type=int, default=5, help="evaluations averaged at the end")
    ap.add_argument("--after-steps", type=float, default=12e6, help="phase-1 share counted after this step")
    ap.add_argument("--plot", default=None)
    ap.add_argument("--title", default="learning curves, same config and seed")
    args = ap.parse_args()
    runs = {}
    for item in args.runs:
        name, sep, path = item.partition("=")
        if not sep:
            raise SystemExit(f"{item!r}: expected NAME=PATH")
        runs[name] = read(path)
    for name, rows in runs.items():
        print(name, json.dumps(summary(rows, args.last, args.after_steps), indent=2))
    if args.plot:
        plot(runs, args.plot, args.title)


if __name__ == "__main__":
    main()
