#!/usr/bin/env bash
# Session 26: is the default config's training the same, bit for bit, before (7d188aa) and after this
# session's changes to the program (29d9384 and later)? The first 100,000 env steps of `python train.py`
# (seed 0) at each commit, one after the other on this CPU; then the logged keys that differ.
# Run from the repo root: bash docs/bench/cpu-2026-12-20-s26/default_same.sh /tmp/same26 [COMMIT]
set -euo pipefail
W=${1:?a scratch folder}; after=${2:-HEAD}
for c in 7d188aa "$after"; do
  rm -rf "$W/$c"; mkdir -p "$W/$c/code"; git archive "$c" | tar -x -C "$W/$c/code"
  (cd "$W/$c/code" && PYTHONPATH=$PWD CMSAC_COMPILE_CACHE=off python train.py --out "$W/$c/run" --no-progress \
     --set train.total_env_steps=100000 2>&1 | grep -E "compiled|done:")
done
python - "$W" 7d188aa "$after" <<'PY'
import json, sys
w, a, b = sys.argv[1:]
rows = [[json.loads(l) for l in open(f"{w}/{c}/run/metrics.jsonl")] for c in (a, b)]
clock = {"wall_s", "env_steps_per_s"}
diff = sorted({k for x, y in zip(*rows) for k in x if k not in clock and x[k] != y.get(k)})
print(f"rows {len(rows[0])} and {len(rows[1])}; keys that differ:", diff or "none")
PY
