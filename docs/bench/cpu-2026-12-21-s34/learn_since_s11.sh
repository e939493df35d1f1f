#!/usr/bin/env bash
# Session 34: does the training program compute what it computed before session 12 (fc3e2fd: session
# 10's paper runs' training code; session 11 changed only the sweep, the Pallas kernels, off by
# default, benchmarks and docs)? fc3e2fd's configs/smoke.yaml
# trained at fc3e2fd and at 9a72c1b (this session's update), at 9a72c1b both with the default
# algo.critic_inputs=per_critic and with shared (the passes as they were), each with an empty
# compilation cache on this CPU; then which logged numbers (the keys both write) and which arrays
# of the last checkpoint's actor differ from fc3e2fd's, and by how much.
# Run from the repo root: bash docs/bench/cpu-2026-12-21-s34/learn_since_s11.sh /tmp/s34since
set -euo pipefail
W=${1:?a scratch folder}
export MUJOCO_GL=egl JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=1 XLA_FLAGS=--xla_backend_optimization_level=1
for c in fc3e2fd 9a72c1b; do rm -rf "$W/$c"; mkdir -p "$W/$c/code"; git archive "$c" | tar -x -C "$W/$c/code"; done
git show fc3e2fd:configs/smoke.yaml > "$W/smoke_fc3e2fd.yaml"; rm -rf "$W/runs"; mkdir -p "$W/runs"
train() {  # name, commit, extra args
  local name=$1 c=$2; shift 2
  (cd "$W/$c/code" && JAX_COMPILATION_CACHE_DIR=$W/$name.jax PYTHONPATH=$PWD /usr/bin/time -f "$name: wall %e s" \
     python3 train.py --config "$W/smoke_fc3e2fd.yaml" --out "$W/runs/$name" --no-progress "$@" 2>&1 | grep -E "compiled|wall")
}
train fc3e2fd fc3e2fd
train per_critic 9a72c1b
train shared 9a72c1b --set algo.critic_inputs=shared
python3 - "$W" 2>&1 <<'PY' | grep -v -i "warn"
import json, sys, jax, numpy as np, orbax.checkpoint as ocp
w = sys.argv[1]
rows = lambda n: [json.loads(l) for l in open(f"{w}/runs/{n}/metrics.jsonl")]
actor = lambda n: jax.tree.leaves(ocp.StandardCheckpointer().restore(f"{w}/runs/{n}/checkpoints/1600/actor"))
clock = {"wall_s", "env_steps_per_s"}
base = rows("fc3e2fd")
for n in ("per_critic", "shared"):
    other = rows(n)
    keys = [k for k in base[0] if k in other[-1] and k not in clock]
    pairs = [(a[k], b[k]) for a, b in zip(base, other) for k in keys if k in a and k in b]
    diff = [abs(x - y) / max(abs(x), 1e-30) for x, y in pairs if x != y]
    leaves = [(np.asarray(x), np.asarray(y)) for x, y in zip(actor("fc3e2fd"), actor(n))]
    bad = [float(np.max(np.abs(x - y)) / max(np.max(np.abs(x)), 1e-30)) for x, y in leaves if not np.array_equal(x, y)]
    print(f"{n} against fc3e2fd: {len(diff)} of {len(pairs)} logged numbers differ"
          + (f" (largest relative difference {max(diff):.1e})" if diff else "")
          + f"; {len(bad)} of {len(leaves)} actor arrays differ" + (f" (largest {max(bad):.1e} of the leaf's largest value)" if bad else ""))
PY
