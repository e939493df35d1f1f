#!/usr/bin/env bash
# A paper-scale run end to end, timed as a user would time it (process start to finish, compile
# and in-training evaluations included), then its evaluation on every path and under disturbances.
#   bash benchmarks/paper_run.sh configs/paper_ellipse_cmsac.yaml runs/paper-ellipse-cmsac [--set k=v ...]
# EVAL=0 skips the evaluation (e.g. to evaluate elsewhere from the run's actor checkpoint).
set -euo pipefail
config=${1:?config}; out=${2:?output run folder}; shift 2
cd "$(dirname "$0")/.."
export PYTHONUNBUFFERED=1
quiet() { grep --line-buffered -v "Failed to import \(mujoco_\)\?warp"; }  # each line as it comes, less the warp notices
t0=$(date +%s.%N)
python3 train.py --config "$config" --out "$out" --no-progress "$@" 2>&1 | quiet
t1=$(date +%s.%N)
python3 - "$out" "$t0" "$t1" <<'PY'
import json, sys
out, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
s = json.load(open(f"{out}/summary.json"))
rows = [json.loads(l) for l in open(f"{out}/metrics.jsonl")]
first = next(r for r in rows if r["env_steps"] > 0)
# compile_s: the runner compiles before the loop (warm when the compilation cache held the programs)
timing = {"process_s": t1 - t0, "compile_s": s.get("compile_s"), "train_loop_s": s["wall_s"],
          "first_chunk_s": first["wall_s"], "env_steps": s["env_steps"],
          "steady_env_steps_per_s": rows[-1]["env_steps_per_s"]}
json.dump(timing, open(f"{out}/timing.json", "w"), indent=2)
print(json.dumps(timing, indent=2))
PY
[ "${EVAL:-1}" = 0 ] || python3 evaluate.py --run "$out" --no-progress --out "$out/eval" 2>&1 | quiet
