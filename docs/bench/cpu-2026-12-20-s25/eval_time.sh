#!/usr/bin/env bash
# Session 25: evaluate.py's wall time on the smoke run with the suite's evaluate arguments (one run),
# the compilation cache warm (a first evaluation fills it), under cProfile. Run from the repo root:
#   bash docs/bench/cpu-2026-12-20-s25/eval_time.sh /tmp/t25
set -euo pipefail
W=${1:?a scratch folder}
export MUJOCO_GL=egl JAX_COMPILATION_CACHE_DIR=$W/jax JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=1 \
  XLA_FLAGS=--xla_backend_optimization_level=1
[[ -d $W/smoke ]] || python train.py --config configs/smoke.yaml --out $W/smoke --no-progress
args=(--run $W/smoke --trajectories ellipse,square --episodes 6 --disturbance 0,10 --video --video-size 160x120 --no-progress)
[[ -d $W/eval_warm ]] || python evaluate.py "${args[@]}" --out $W/eval_warm > /dev/null 2>&1
rm -rf $W/eval_prof
python -m cProfile -o $W/eval.prof evaluate.py "${args[@]}" --out $W/eval_prof > /dev/null 2>&1
python -c "import pstats; pstats.Stats('$W/eval.prof').sort_stats('cumulative').print_stats(3)" | grep -E "function calls|main\)"
