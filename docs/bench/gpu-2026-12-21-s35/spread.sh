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
  python3 benchmarks/compare_runs.py "float32=$F" "current, seeds 0-8=$N" "current shared, seed 0=$S/next/paper_shared0/metrics.jsonl" --last $n
done
