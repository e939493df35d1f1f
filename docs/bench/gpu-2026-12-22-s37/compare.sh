# session 37: the paper's comparison at paper scale, C-MSAC (session 36's default 8-seed sweep on an
# H200) against MSAC (the sweep of calls/msac.sh, the same seeds 0-7, unpacked into sweeps/msac),
# over the last 5 and the last 13 evaluations, with compare_runs' --tests: Welch's t and
# Mann-Whitney's U (two-sided) on each run's mean target reward, lift reward and on-target ratio.
cd "$(dirname "$0")/../../.."
C=docs/bench/gpu-2026-12-21-s36/sweeps/default; M=docs/bench/gpu-2026-12-22-s37/sweeps/msac
for n in 5 13; do
  [ $n = 13 ] && plot=(--plot docs/bench/gpu-2026-12-22-s37/learning_curves.png --title "paper ellipse: C-MSAC (H200) and MSAC (H100), 8 seeds each, one vmapped program per algorithm")
  python3 benchmarks/compare_runs.py "C-MSAC=$C/run-*" "MSAC=$M/run-*" --last $n --tests "${plot[@]}" | grep -v ": docs/bench/"
done
