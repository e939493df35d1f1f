# session 21: the default config (seed 0) with and without train.eval_trajectories=[square,triangle], one after
# the other on this CPU, each compiling afresh (CMSAC_COMPILE_CACHE=off); then compare_runs over the two.
# Output in this folder: unseen.txt, both runs' metrics and summaries, and the learning curves
# (docs/img/default-cpu-unseen-paths.png). A later session's folder as the argument puts the metrics
# and summaries there, and the curves beside them, not in docs/img.
d=${1:-docs/bench/cpu-2026-12-18-s21}; R=/tmp/unseen-$(basename $d); rm -rf $R; mkdir -p $R
for v in plain unseen; do
  [[ $v == unseen ]] && set -- --set 'train.eval_trajectories=[square,triangle]' || set --
  /usr/bin/time -f "$v: wall %e s" env CMSAC_COMPILE_CACHE=off python train.py --out $R/$v --no-progress "$@" 2>&1 \
    | grep -E "compiled|done:|wall"
  cp $R/$v/metrics.jsonl $d/${v}_metrics.jsonl; cp $R/$v/summary.json $d/${v}_summary.json
done
[[ $d == docs/bench/cpu-2026-12-18-s21 ]] && curves=docs/img/default-cpu-unseen-paths.png || curves=$d/unseen_learning_curve.png
cp $R/unseen/learning_curve.png $curves
python benchmarks/compare_runs.py plain=$R/plain unseen=$R/unseen
# every number the plain run logged, the unseen run logged too, equal (wall-clock keys aside)
python - $d <<'PY'
import json, sys
d = sys.argv[1]
rows = [[json.loads(l) for l in open(f"{d}/{v}_metrics.jsonl")] for v in ("plain", "unseen")]
clock = {"wall_s", "env_steps_per_s", "chunk_s"}
diff = sorted({k for a, b in zip(*rows) for k in a if k not in clock and a[k] != b.get(k)})
print("keys of the plain run that differ in the unseen run:", diff or "none",
      "| wall_s", rows[0][-1]["wall_s"], rows[1][-1]["wall_s"])
PY
