#!/usr/bin/env bash
# Every single-GPU speed figure of docs/performance.md, within 10 minutes. Results land in $1
# (one JSON and one log per benchmark); a benchmark that fails or overruns its share of the
# time is reported and the next one still runs.
#   bash benchmarks/run_all.sh runs/bench
set -uo pipefail
out=$(realpath -m "${1:-runs/bench}")
cd "$(dirname "$0")/.."
if compgen -G "$out/*.json" > /dev/null; then  # each benchmark would refuse its own file: say so once
  echo "error: $out already holds results, which are never overwritten; name another folder" >&2; exit 2
fi
mkdir -p "$out"
export PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/gpu.txt" || true
paper=configs/paper_ellipse_cmsac.yaml
status=0
bench() {  # name, seconds allowed, command...
  local name=$1 limit=$2; shift 2
  echo "== $name (at most ${limit} s): $*"
  timeout "$limit" "$@" 2>&1 | grep --line-buffered -v "Failed to import \(mujoco_\)\?warp" | tee "$out/$name.log"
  local rc=${PIPESTATUS[0]}
  [ "$rc" -eq 0 ] || { echo "== $name exited $rc"; status=1; }
}
bench env_throughput 60 python3 benchmarks/env_throughput.py --batch-sizes 16384 --steps 100 \
  --out "$out/env_throughput.json"
bench update_throughput 45 python3 benchmarks/update_throughput.py --config $paper --batch-sizes 512 \
  --updates 1000 --out "$out/update_throughput.json"
bench train_e2e 75 python3 benchmarks/train_e2e.py --config $paper --chunks 2 --out "$out/train_e2e.json"
bench sweep_scaling 170 python3 benchmarks/sweep_scaling.py --config $paper --runs 1,4,16 --chunks 1 \
  --set train.chunk_iterations=20 --set train.num_envs=256 --set train.buffer_capacity=200000 \
  --out "$out/sweep_scaling.json"
bench compile_time 95 python3 benchmarks/compile_time.py --config $paper --modes cold,warm \
  --out "$out/compile_time.json"
bench profile_step 150 python3 benchmarks/profile_step.py --config $paper --iterations 20 \
  --out "$out/profile_step.json"
exit $status
