#!/usr/bin/env bash
# Session 26: how long train.py takes to refuse an existing run folder, and how much of it is imports
# (python -X importtime, the cumulative microseconds of the top-level modules). Run from the repo root.
set -euo pipefail
out=$(mktemp -d); echo "a file the refusal must keep" > "$out/notes.txt"  # an empty folder would be used
/usr/bin/time -f "refusal: wall %e s" python train.py --config configs/smoke.yaml --out "$out" --no-progress 2>&1 | grep -E "^error|wall" || true
python -X importtime -c "import cmsac_jax" 2>&1 | grep -E "\| cmsac_jax$"
python -X importtime -c "import envs" 2>&1 | grep -E "\| envs$"
test "$(cat "$out/notes.txt")" = "a file the refusal must keep" && rm -r "$out"
