# session 34: the paper run of 9a72c1b (seed 0, H100) against session 11's six float32 runs
# (docs/bench/cpu-2026-12-14-s11/spread_command.txt), over the last 5 and the last 13 evaluations
cd "$(dirname "$0")/../../.."
for n in 5 13; do
  python3 benchmarks/compare_runs.py "float32=docs/bench/h100-2026-12-14-s3/paper_run_solver24_metrics.jsonl,docs/bench/h100-2026-12-14-s6/paper_seed0_default_metrics.jsonl,docs/bench/h100-2026-12-14-s6/paper_seed1_default_metrics.jsonl,docs/bench/h100-2026-12-14-s8/paper_conc0_metrics.jsonl,docs/bench/h100-2026-12-14-s10/call4/metrics.jsonl,docs/bench/h100-2026-12-14-s10/call2/paper/metrics.jsonl" "session 34=docs/bench/gpu-2026-12-21-s34/final/paper_final/metrics.jsonl" --last $n
done
