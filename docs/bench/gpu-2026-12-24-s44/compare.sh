# Session 44: its paper run (seed 0, one H200) against session 35's nine runs of the defaults
# (seeds 0-8, one H100), over the last 5 and the last 13 evaluations. Output: compare.txt.
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-21-s35
N=docs/bench/gpu-2026-12-21-s34/final/paper_final/metrics.jsonl,$S/next/paper_seed1/metrics.jsonl,$S/next/paper_seed2/metrics.jsonl
for s in 3 4 5 6 7 8; do N=$N,$S/seeds/paper_seed$s/metrics.jsonl; done
for n in 5 13; do
  python3 benchmarks/compare_runs.py "session 35, seeds 0-8 (H100)=$N" \
    "session 44, seed 0 (H200)=docs/bench/gpu-2026-12-24-s44/paper/metrics.jsonl" --last $n
done
