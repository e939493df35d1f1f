#!/usr/bin/env bash
# Every speed figure of docs/performance.md on one GPU, within 10 minutes. Results land in $1.
#   bash benchmarks/run_all.sh runs/bench
set -euo pipefail
out=$(realpath -m "${1:-runs/bench}")
cd "$(dirname "$0")/.."
mkdir -p "$out"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/gpu.txt" || true
python3 benchmarks/env_throughput.py --batch-sizes 4096,16384 --steps 100 --out "$out/env_throughput.json"
python3 benchmarks/update_throughput.py --config configs/paper_ellipse_cmsac.yaml --batch-sizes 512 \
  --updates 500 --out "$out/update_throughput.json"
python3 benchmarks/train_e2e.py --config configs/paper_ellipse_cmsac.yaml --chunks 2 --out "$out/train_e2e.json"
python3 benchmarks/sweep_scaling.py --config configs/paper_ellipse_cmsac.yaml --runs 1,4,16 --chunks 1 --set train.chunk_iterations=50 \
  --set train.num_envs=256 --set train.buffer_capacity=200000 --out "$out/sweep_scaling.json"
