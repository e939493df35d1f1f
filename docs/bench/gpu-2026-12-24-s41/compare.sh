# session 41: the paper's S-curve comparison at paper scale, C-MSAC against MSAC over seeds 0-7 (on
# one H200, each algorithm in two vmapped sweeps of four seeds: sweeps/<algo>_s0-3 and _s4-7), over the
# last 5 and the last 13 evaluations, with compare_runs' --tests: Welch's t and Mann-Whitney's U
# (two-sided) on each run's mean target reward, lift reward and on-target ratio.
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-24-s41/sweeps
for n in 5 13; do
  [ $n = 13 ] && plot=(--plot docs/bench/gpu-2026-12-24-s41/learning_curves.png --title "paper S-curve: C-MSAC and MSAC (H200), 8 seeds each, two vmapped programs of 4 seeds per algorithm")
  python3 benchmarks/compare_runs.py "C-MSAC=$S/cmsac_s*/run-*" "MSAC=$S/msac_s*/run-*" --last $n --tests "${plot[@]}" | grep -v ": docs/bench/"
done
