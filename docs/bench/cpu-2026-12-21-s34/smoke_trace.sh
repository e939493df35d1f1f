#!/usr/bin/env bash
# Session 34: `train.py --config configs/smoke.yaml` at three commits on this CPU, at the suite's
# settings (LLVM -O1): c80f1fa (before), 80a933d (the arms' kinematics traced once per step),
# 5f16ce6 (Mechanics: the physics and IK traced once per scene, shared by the training path's env
# and the unseen path's of train.eval_trajectories). Each commit first with an empty compilation
# cache (cold: "compiled ... in N s"), then twice from it (warm: what every later train.py of the
# suite pays), the warm runs of the three commits interleaved. Then the equations in one traced
# step, and which logged numbers or saved arrays differ from c80f1fa's.
# Run from the repo root: bash docs/bench/cpu-2026-12-21-s34/smoke_trace.sh /tmp/s34bench
set -euo pipefail
W=${1:?a scratch folder}
commits=(c80f1fa 80a933d 5f16ce6)
export MUJOCO_GL=egl JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=1 XLA_FLAGS=--xla_backend_optimization_level=1
train() {  # commit, run name
  (cd "$W/$1/code" && JAX_COMPILATION_CACHE_DIR=$W/$1/jax PYTHONPATH=$PWD /usr/bin/time -f "$1 $2: wall %e s" \
     python3 train.py --config configs/smoke.yaml --out "$W/$1/$2" --no-progress 2>&1 | grep -E "compiled|loaded|wall")
}
for c in "${commits[@]}"; do
  rm -rf "$W/$c"; mkdir -p "$W/$c/code"; git archive "$c" | tar -x -C "$W/$c/code"
  train "$c" cold
done
for i in 1 2; do for c in "${commits[@]}"; do train "$c" warm$i; done; done
for c in "${commits[@]}"; do
  (cd "$W/$c/code" && PYTHONPATH=$PWD python3 - "$c" 2>&1 <<'PY' | grep equations
import sys, jax, jax.numpy as jnp, envs
from jax._src import core
def count(j, seen):  # each distinct jaxpr once: a jitted call traced once is one trace however often it is called
    n = 0
    for e in j.eqns:
        n += 1
        for sub in core.jaxprs_in_params(e.params):
            if id(sub) not in seen:
                seen.add(id(sub)); n += count(sub, seen)
    return n
env = envs.make("tray_balance", trajectory="ellipse", episode_length=50)
s = jax.eval_shape(env.reset, jax.random.PRNGKey(0))
j = jax.make_jaxpr(env.step)(s, jax.ShapeDtypeStruct((12,), jnp.float32))
print(f"{sys.argv[1]}: {count(j.jaxpr, set())} equations in one traced step")
PY
  )
done
python3 - "$W" "${commits[@]}" 2>&1 <<'PY' | grep -v -i "warn"
import json, sys, jax, numpy as np, orbax.checkpoint as ocp
w, first, *rest = sys.argv[1:]
rows = lambda c: [json.loads(l) for l in open(f"{w}/{c}/cold/metrics.jsonl")]
leaves = lambda c, part: jax.tree.leaves(ocp.StandardCheckpointer().restore(f"{w}/{c}/cold/checkpoints/1600/{part}"))
clock = {"wall_s", "env_steps_per_s"}
for c in rest:
    a, b = rows(first), rows(c)
    n = sum(1 for r in a for k in r if k not in clock)
    diff = sum(ra[k] != rb[k] for ra, rb in zip(a, b) for k in ra if k not in clock)
    arrays = {part: sum(not np.array_equal(x, y, equal_nan=True) for x, y in zip(leaves(first, part), leaves(c, part)))
              for part in ("state", "actor")}
    print(f"{c} against {first}: {diff} of {n} logged numbers differ; arrays of the last checkpoint that differ: {arrays}")
PY
