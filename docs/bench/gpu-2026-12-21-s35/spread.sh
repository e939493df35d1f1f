# session 35: the paper runs of the current code (9a72c1b on) at the defaults, seeds 0 to 8 on one
# H100 (seed 0 is session 34's final/ run), against session 11's six float32 runs
# (docs/bench/cpu-2026-12-14-s11/spread_command.txt), over the last 5 and the last 13 evaluations;
# and seed 0 with algo.critic_inputs=shared on its own.
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-21-s35
F=docs/bench/h100-2026-12-14-s3/paper_run_solver24_metrics.jsonl,docs/bench/h100-2026-12-14-s6/paper_seed0_default_metrics.jsonl,docs/bench/h100-2026-12-14-s6/paper_seed1_default_metrics.jsonl,docs/bench/h100-2026-12-14-s8/paper_conc0_metrics.jsonl,docs/bench/h100-2026-12-14-s10/call4/metrics.jsonl,docs/bench/h100-2026-12-14-s10/call2/paper/metrics.jsonl
N=docs/bench/gpu-2026-12-21-s34/final/paper_final/metrics.jsonl,$S/next/paper_seed1/metrics.jsonl,$S/next/paper_seed2/metrics.jsonl
for s in 3 4 5 6 7 8; do N=$N,$S/seeds/paper_seed$s/metrics.jsonl; done
for n in 5 13; do
  [ $n = 13 ] && plot=(--plot $S/learning_curves.png --title "paper ellipse C-MSAC on an H100: six float32 runs (sessions 3-10) and nine seeds of the current code")
  python3 benchmarks/compare_runs.py "float32=$F" "current, seeds 0-8=$N" "current shared, seed 0=$S/next/paper_shared0/metrics.jsonl" --last $n "${plot[@]}"
done
# the two groups' target reward, tested: Welch's t and Mann-Whitney's U (two-sided)
python3 - "$F" "$N" <<'PY'
import sys
from scipy import stats
sys.path.insert(0, "benchmarks")
from compare_runs import read, summary
groups = [[summary(read(p), n, 0)[f"last{n}_mean/eval/target_reward"] for p in g.split(",")]
          for g in sys.argv[1:] for n in (5, 13)]
for n, (a, b) in zip((5, 13), ((groups[0], groups[2]), (groups[1], groups[3]))):
    t = stats.ttest_ind(b, a, equal_var=False); u = stats.mannwhitneyu(b, a)
    print(f"last {n}: float32 {sum(a)/len(a):.3f} (n={len(a)}), current {sum(b)/len(b):.3f} (n={len(b)}); "
          f"Welch t={t.statistic:.2f} p={t.pvalue:.3f}; Mann-Whitney U={u.statistic:.0f} p={u.pvalue:.3f}")
PY
