# session 36: three 8-seed sweeps of the paper config on one H200 (seeds 0-7, each sweep one vmapped
# program: the defaults, algo.actor_critics=previous, algo.critic_update=selected), against each
# other and against session 35's nine single default runs on an H100 and session 11's six float32
# runs, over the last 5 and the last 13 evaluations; then Welch's t and Mann-Whitney's U (two-sided)
# on each run's mean target reward.
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-21-s36/sweeps; P=docs/bench/gpu-2026-12-21-s35
F=docs/bench/h100-2026-12-14-s3/paper_run_solver24_metrics.jsonl,docs/bench/h100-2026-12-14-s6/paper_seed0_default_metrics.jsonl,docs/bench/h100-2026-12-14-s6/paper_seed1_default_metrics.jsonl,docs/bench/h100-2026-12-14-s8/paper_conc0_metrics.jsonl,docs/bench/h100-2026-12-14-s10/call4/metrics.jsonl,docs/bench/h100-2026-12-14-s10/call2/paper/metrics.jsonl
N=docs/bench/gpu-2026-12-21-s34/final/paper_final/metrics.jsonl,$P/next/paper_seed1/metrics.jsonl,$P/next/paper_seed2/metrics.jsonl
for s in 3 4 5 6 7 8; do N=$N,$P/seeds/paper_seed$s/metrics.jsonl; done
groups=("float32 (s3-s10, H100)=$F" "default, 9 runs (s35, H100)=$N" "default sweep (H200)=$S/default/run-*"
        "previous sweep (H200)=$S/previous/run-*" "selected sweep (H200)=$S/selected/run-*")
for n in 5 13; do
  [ $n = 13 ] && plot=(--plot docs/bench/gpu-2026-12-21-s36/learning_curves.png --title "paper ellipse C-MSAC: 8-seed sweeps on an H200 (default, actor_critics=previous, critic_update=selected) and earlier single runs")
  python3 benchmarks/compare_runs.py "${groups[@]}" --last $n "${plot[@]}" | grep -v ": docs/bench/"
done
python3 - "${groups[@]}" <<'PY'
import sys
from scipy import stats
sys.path.insert(0, "benchmarks")
from compare_runs import expand, read, summary
groups = {g.split("=", 1)[0]: expand(g.split("=", 1)[1]) for g in sys.argv[1:]}
for n in (5, 13):
    key = f"last{n}_mean/eval/target_reward"
    v = {name: [summary(read(p), n, 0)[key] for p in paths] for name, paths in groups.items()}
    defaults = v["default, 9 runs (s35, H100)"] + v["default sweep (H200)"]
    pairs = [("default sweep (H200)", v["default sweep (H200)"], "default, 9 runs (s35, H100)", v["default, 9 runs (s35, H100)"])]
    for lever in ("previous sweep (H200)", "selected sweep (H200)"):
        pairs += [(lever, v[lever], "default sweep (H200)", v["default sweep (H200)"]),
                  (lever, v[lever], "all 17 default runs", defaults)]
    for a_name, a, b_name, b in pairs:
        t = stats.ttest_ind(a, b, equal_var=False); u = stats.mannwhitneyu(a, b)
        print(f"last {n:2d}: {a_name} {sum(a)/len(a):.3f} (n={len(a)}) vs {b_name} {sum(b)/len(b):.3f} (n={len(b)}): "
              f"Welch t={t.statistic:.2f} p={t.pvalue:.3f}; Mann-Whitney U={u.statistic:.0f} p={u.pvalue:.3f}")
PY
