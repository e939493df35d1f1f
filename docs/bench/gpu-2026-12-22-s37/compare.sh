# session 37: the paper's comparison at paper scale, C-MSAC (session 36's default 8-seed sweep on an
# H200) against MSAC (this session's 8-seed sweep, the same seeds 0-7), over the last 5 and the last
# 13 evaluations; then Welch's t and Mann-Whitney's U (two-sided) on each run's mean of the target
# reward, the lift reward and the on-target ratio.
cd "$(dirname "$0")/../../.."
C=docs/bench/gpu-2026-12-21-s36/sweeps/default; M=docs/bench/gpu-2026-12-22-s37/sweeps/msac
groups=("C-MSAC=$C/run-*" "MSAC=$M/run-*")
for n in 5 13; do
  [ $n = 13 ] && plot=(--plot docs/bench/gpu-2026-12-22-s37/learning_curves.png --title "paper ellipse: C-MSAC and MSAC, 8 seeds each (one vmapped program per algorithm, H200)")
  python3 benchmarks/compare_runs.py "${groups[@]}" --last $n "${plot[@]}" | grep -v ": docs/bench/"
done
python3 - "${groups[@]}" <<'PY'
import sys
from scipy import stats
sys.path.insert(0, "benchmarks")
from compare_runs import expand, read, summary
groups = {g.split("=", 1)[0]: expand(g.split("=", 1)[1]) for g in sys.argv[1:]}
for n in (5, 13):
    for m in ("target_reward", "lift_reward", "on_target_ratio"):
        key = f"last{n}_mean/eval/{m}"
        a, b = ([summary(read(p), n, 0)[key] for p in paths] for paths in groups.values())
        t = stats.ttest_ind(a, b, equal_var=False); u = stats.mannwhitneyu(a, b)
        print(f"last {n:2d} {m}: C-MSAC {sum(a)/len(a):.3f} vs MSAC {sum(b)/len(b):.3f} (n={len(a)}, {len(b)}): "
              f"Welch t={t.statistic:.2f} p={t.pvalue:.3g}; Mann-Whitney U={u.statistic:.0f} p={u.pvalue:.3g}")
PY
