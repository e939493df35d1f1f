# session 49: the learning check for algo.critic_inputs=per_critic_selected with XLA's dot merger off
# (call 3: paper runs at seeds 0 and 1 on an H100) against session 35's nine seeds of the default program
# (seeds 0-8 on an H100; the learner's numbers are unchanged since), over the last 5 and the last 13
# evaluations, with compare_runs' --tests (Welch's t and Mann-Whitney's U, two-sided, on each run's mean).
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-21-s35
N=docs/bench/gpu-2026-12-21-s34/final/paper_final/metrics.jsonl,$S/next/paper_seed1/metrics.jsonl,$S/next/paper_seed2/metrics.jsonl
for s in 3 4 5 6 7 8; do N=$N,$S/seeds/paper_seed$s/metrics.jsonl; done
B=docs/bench/gpu-2026-12-24-s49/call3
for n in 5 13; do
  [ $n = 13 ] && plot=(--plot docs/bench/gpu-2026-12-24-s49/learning_curves.png --title "paper ellipse C-MSAC on an H100: the default (9 seeds) and per_critic_selected without the dot merger (2 seeds)")
  python3 benchmarks/compare_runs.py "default, seeds 0-8=$N" "selected, no merger, seeds 0-1=$B/s0_metrics.jsonl,$B/s1_metrics.jsonl" \
    --last $n --tests "${plot[@]}" | grep -v ": docs/bench/"
done
