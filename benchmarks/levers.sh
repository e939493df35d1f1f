#!/usr/bin/env bash
# Speed levers measured, not assumed: each variant in its own process on the same machine,
# against the default in the same call. Results land in $1.
#   bash benchmarks/levers.sh runs/levers
set -uo pipefail
out=$(realpath -m "${1:-runs/levers}")
cd "$(dirname "$0")/.."
mkdir -p "$out"
export PYTHONUNBUFFERED=1
paper=configs/paper_ellipse_cmsac.yaml
upd() {  # name, then env assignments for the variant
  local name=$1; shift
  echo "== updates: $name"
  env "$@" timeout 60 python3 benchmarks/update_throughput.py --config $paper --batch-sizes 512 --updates 1000 \
    --out "$out/updates_$name.json" 2>&1 | grep -E "cmsac|rror"
}
echo "== env: ik_iterations=1"
timeout 60 python3 benchmarks/env_throughput.py --batch-sizes 16384 --steps 100 --env-set ik_iterations=1 \
  --out "$out/env_ik1.json" 2>&1 | grep -E "^ *[0-9]|rror"
upd default
upd cmdbuf_while XLA_FLAGS="--xla_gpu_enable_command_buffer=FUSION,CUBLAS,CUBLASLT,CUSTOM_CALL,CUDNN,CONDITIONAL,WHILE --xla_gpu_graph_min_graph_size=1"
upd highest JAX_DEFAULT_MATMUL_PRECISION=highest
upd tf32 JAX_DEFAULT_MATMUL_PRECISION=tensorfloat32
