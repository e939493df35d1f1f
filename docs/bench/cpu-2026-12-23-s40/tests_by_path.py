"""Session 40: C-MSAC's eight runs against MSAC's on each path and disturbance of eval_paper.sh's
evaluation (eval/eval.json): Welch's t and Mann-Whitney's U (two-sided) on each run's mean over its
100 episodes.  python3 docs/bench/cpu-2026-12-23-s40/tests_by_path.py [EVAL_JSON]"""

import json
import os
import sys

from scipy import stats

path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "eval", "eval.json")
runs = json.load(open(path))["runs"]
groups = {"C-MSAC": [r for n, r in runs.items() if n.startswith("default/")],
          "MSAC": [r for n, r in runs.items() if n.startswith("msac/")]}
c, m = groups["C-MSAC"], groups["MSAC"]


def row(what, a, b):
    t = stats.ttest_ind(a, b, equal_var=False)
    u = stats.mannwhitneyu(a, b, alternative="two-sided")
    mean = lambda x: sum(x) / len(x)
    print(f"{what:34s} C-MSAC {mean(a):.3f}  MSAC {mean(b):.3f}  Welch t={t.statistic:6.2f} p={t.pvalue:.3g}  "
          f"U={u.statistic:4.0f} p={u.pvalue:.3g}")


print(f"{len(c)} C-MSAC runs, {len(m)} MSAC runs")
for traj in c[0]["trajectories"]:
    for key in ("target_reward_mean", "lift_reward_mean", "on_target_ratio_mean"):
        row(f"{traj} {key[:-5]}", [r["trajectories"][traj][key] for r in c], [r["trajectories"][traj][key] for r in m])
for i, e in enumerate(c[0]["robustness"]):
    row(f"ellipse, {e['magnitude']:g} N: target_reward", [r["robustness"][i]["target_reward_mean"] for r in c],
        [r["robustness"][i]["target_reward_mean"] for r in m])
