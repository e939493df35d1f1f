"""C-MSAC's runs against MSAC's on each path and disturbance of an evaluation's eval.json (by each
run's `algo`): Welch's t and Mann-Whitney's U (two-sided) on each run's mean over its episodes, with the runs'
mean ± sample std and median.
Session 40 (eval_paper.sh's evaluation, the default) and session 41 (eval_scurve.sh's).
    python3 docs/bench/cpu-2026-12-23-s40/tests_by_path.py [EVAL_JSON]"""

import json
import os
import sys

import numpy as np
from scipy import stats

path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "eval", "eval.json")
runs = json.load(open(path))["runs"]
c = [r for r in runs.values() if r["algo"] == "cmsac"]
m = [r for r in runs.values() if r["algo"] == "msac"]


def row(what, a, b):
    t = stats.ttest_ind(a, b, equal_var=False)
    u = stats.mannwhitneyu(a, b, alternative="two-sided")
    group = lambda x: f"{np.mean(x):.3f} ± {np.std(x, ddof=1):.3f} (median {np.median(x):.3f})"
    print(f"{what:34s} C-MSAC {group(a)}  MSAC {group(b)}  "
          f"Welch t={t.statistic:6.2f} p={t.pvalue:.3g}  U={u.statistic:4.0f} p={u.pvalue:.3g}")


print(f"{len(c)} C-MSAC runs, {len(m)} MSAC runs")
for traj in c[0]["trajectories"]:
    for key in ("target_reward_mean", "lift_reward_mean", "on_target_ratio_mean"):
        row(f"{traj} {key[:-5]}", [r["trajectories"][traj][key] for r in c], [r["trajectories"][traj][key] for r in m])
for i, e in enumerate(c[0]["robustness"]):
    row(f"{c[0]['trained_on']}, {e['magnitude']:g} N: target_reward", [r["robustness"][i]["target_reward_mean"] for r in c],
        [r["robustness"][i]["target_reward_mean"] for r in m])
