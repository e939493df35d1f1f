#!/usr/bin/env bash
# Session 26: `train.py --config configs/smoke.yaml` at three commits, one after the other on this CPU,
# each first with an empty compilation cache (cold: "compiled ... in N s") and then with it filled
# (warm: "loaded ... in N s", what every later train.py of the suite pays), at the suite's settings
# (LLVM -O1). The commits: 7d188aa (before), 5f13db2 (the env step jitted once per env), 29d9384
# (the training path and the eval paths in one rollout). Then which logged numbers differ from
# 7d188aa's. Run from the repo root: bash docs/bench/cpu-2026-12-20-s26/smoke_compile.sh /tmp/s26
set -euo pipefail
W=${1:?a scratch folder}
commits=(7d188aa 5f13db2 29d9384)
for c in "${commits[@]}"; do
  rm -rf "$W/$c"; mkdir -p "$W/$c/code"; git archive "$c" | tar -x -C "$W/$c/code"
  (cd "$W/$c/code" && export MUJOCO_GL=egl JAX_COMPILATION_CACHE_DIR=$W/$c/jax JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=1 \
      XLA_FLAGS=--xla_backend_optimization_level=1 PYTHONPATH=$PWD
   for run in cold warm; do
     /usr/bin/time -f "$c $run: wall %e s" python train.py --config configs/smoke.yaml --out "$W/$c/$run" --no-progress 2>&1 \
       | grep -E "compiled|loaded|wall"
   done)
done
python - "$W" "${commits[@]}" <<'PY'
import json, sys
w, first, *rest = sys.argv[1:]
rows = lambda c: [json.loads(l) for l in open(f"{w}/{c}/cold/metrics.jsonl")]
clock = {"wall_s", "env_steps_per_s"}
for c in rest:
    diff = {k: max(abs(a[k] - b[k]) / max(abs(a[k]), 1e-30) for a, b in zip(rows(first), rows(c)))
            for k in rows(first)[0] if k not in clock and any(a[k] != b[k] for a, b in zip(rows(first), rows(c)))}
    print(f"{c} against {first}: keys that differ (largest relative difference):",
          {k: f"{v:.1e}" for k, v in sorted(diff.items())} or "none")
PY
