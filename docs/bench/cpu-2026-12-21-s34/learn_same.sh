#!/usr/bin/env bash
# Session 34: `train.py --config configs/smoke.yaml` on this CPU at a3d33e0 (every update's batch drawn
# ahead of the update scan, session 12) and 9a72c1b (each drawn inside the scan again), each with an
# empty compilation cache; then which logged numbers or saved arrays differ.
# Run from the repo root: bash docs/bench/cpu-2026-12-21-s34/learn_same.sh /tmp/s34learn
set -euo pipefail
W=${1:?a scratch folder}
commits=(a3d33e0 9a72c1b)
export MUJOCO_GL=egl JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=1 XLA_FLAGS=--xla_backend_optimization_level=1
for c in "${commits[@]}"; do
  rm -rf "$W/$c"; mkdir -p "$W/$c/code"; git archive "$c" | tar -x -C "$W/$c/code"
  (cd "$W/$c/code" && JAX_COMPILATION_CACHE_DIR=$W/$c/jax PYTHONPATH=$PWD /usr/bin/time -f "$c: wall %e s" \
     python3 train.py --config configs/smoke.yaml --out "$W/$c/cold" --no-progress 2>&1 | grep -E "compiled|wall")
done
python3 - "$W" "${commits[@]}" 2>&1 <<'PY' | grep -v -i "warn"
import json, sys, jax, numpy as np, orbax.checkpoint as ocp
w, a_, b_ = sys.argv[1:]
rows = lambda c: [json.loads(l) for l in open(f"{w}/{c}/cold/metrics.jsonl")]
leaves = lambda c, part: jax.tree.leaves(ocp.StandardCheckpointer().restore(f"{w}/{c}/cold/checkpoints/1600/{part}"))
clock = {"wall_s", "env_steps_per_s"}
a, b = rows(a_), rows(b_)
n = sum(1 for r in a for k in r if k not in clock)
diff = sum(ra[k] != rb[k] for ra, rb in zip(a, b) for k in ra if k not in clock)
arrays = {part: sum(not np.array_equal(x, y, equal_nan=True) for x, y in zip(leaves(a_, part), leaves(b_, part)))
          for part in ("state", "actor")}
print(f"{b_} against {a_}: {diff} of {n} logged numbers differ; arrays of the last checkpoint that differ: {arrays}")
PY
