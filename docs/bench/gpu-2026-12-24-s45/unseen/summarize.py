"""Session 45's paper run with the unseen paths evaluated while training (run/), against session 34's run of
the same config and seed on another H100: the eval target reward over the last 5 and 13 evaluations and
at the best evaluation, per path, and the first chunks' critic losses (where two machines' programs part).
Run from the repository root: python docs/bench/gpu-2026-12-24-s45/unseen/summarize.py"""

import json

RUNS = {"session 45 (unseen paths evaluated)": "docs/bench/gpu-2026-12-24-s45/unseen/run/metrics.jsonl",
        "session 34 (final/)": "docs/bench/gpu-2026-12-21-s34/final/paper_final/metrics.jsonl"}
KEYS = ("eval/target_reward", "eval/lift_reward", "eval/triangle/target_reward", "eval/square/target_reward")

for name, path in RUNS.items():
    rows = [json.loads(line) for line in open(path)]
    evals = [r for r in rows if r.get("eval/env_steps") == r["env_steps"]]  # the lines of an evaluation
    print(f"{name}: {len(evals)} evaluations; critic loss of chunks 1-2: "
          f"{[round(r['loss/critic'], 6) for r in rows[1:3]]}")
    for k in KEYS:
        if k in evals[-1]:
            best = max(evals, key=lambda r: r[k])
            print(f"  {k}: last 5 {sum(r[k] for r in evals[-5:]) / 5:.3f}, last 13 {sum(r[k] for r in evals[-13:]) / 13:.3f}, "
                  f"best {best[k]:.3f} at {best['env_steps']:,}")
    if "eval/square/target_reward" in evals[-1]:
        print("  square, each evaluation:", [round(r["eval/square/target_reward"], 2) for r in evals])
