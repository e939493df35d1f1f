# session 40: the paper's comparison on seen and unseen paths. The final actors of the 8-seed
# C-MSAC default sweep (session 36, one H200) and of the 8-seed MSAC sweep (session 40, one H100;
# the same seeds 0-7) evaluated on this 2-core CPU as a user would: every run on the seen ellipse,
# the unseen s_curve, square and triangle, and under 0-40 N disturbances, 100 episodes each, fixed
# evaluation seeds,. OUT (default /tmp/eval40) must not exist; its
# eval.json, eval.md and figures are what docs/results.md cites.
cd "$(dirname "$0")/../../.."
/usr/bin/time -v python3 evaluate.py --run docs/bench/gpu-2026-12-21-s36/sweeps/default \
    --run docs/bench/gpu-2026-12-22-s37/sweeps/msac --no-progress --out ${OUT:-/tmp/eval40} 2>&1 \
    | grep -v "Failed to import \(mujoco_\)\?warp"
