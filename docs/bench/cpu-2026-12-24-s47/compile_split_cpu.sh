# The smoke config's programs (train.eval_trajectories=[square]) compiled as the runner does (all at once,
# no persistent cache), with the evaluation as one program and as its two parts, interleaved twice, on
# this 2-core CPU: bash docs/bench/cpu-2026-12-24-s47/compile_split_cpu.sh > docs/bench/cpu-2026-12-24-s47/compile_split_cpu.txt
for round in 1 2; do
  for e in one parts; do
    python3 benchmarks/compile_time.py --config configs/smoke.yaml --modes concurrent --eval-programs $e 2>&1 \
      | grep -v "warp" | tail -1 | sed "s/^/round $round: /"
  done
done
