# session 41: the paper's S-curve comparison on seen and unseen paths. The 16 runs trained on one
# H200 in session 41 (docs/bench/gpu-2026-12-24-s41/sweeps: C-MSAC and MSAC, seeds 0-3 and 4-7,
# each half one vmapped sweep of configs/paper_scurve_*.yaml) evaluated on this 2-core CPU as a user
# would: every run on the ellipse, the seen s_curve, the square and the triangle, and under 0-40 N
# disturbances on the s_curve, 100 episodes each, fixed evaluation seeds; first the final actors
# (into $OUT/final), then each run's best/ actor (--step best, into $OUT/best). OUT (default
# /tmp/eval41) must not exist; its eval.json, eval.md and figures are what docs/results.md cites.
# Its eval.md and figures group each sweep's four seeds apart, as evaluate.py did when it ran; since
# then evaluate.py joins sweeps that differ only in their seeds into one group of eight.
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-24-s41/sweeps; O=${OUT:-/tmp/eval41}
[ -e "$O" ] && { echo "$O exists: choose another OUT"; exit 1; }
mkdir -p "$O"
for step in final best; do
  [ $step = best ] && extra=(--step best) || extra=()
  echo "== $step"
  /usr/bin/time -v python3 evaluate.py --run $S/cmsac_s0-3 --run $S/cmsac_s4-7 --run $S/msac_s0-3 \
      --run $S/msac_s4-7 "${extra[@]}" --no-progress --out "$O/$step" 2>&1 \
      | grep -v "Failed to import \(mujoco_\)\?warp"
done
