# session 36: the final actors of the three 8-seed paper sweeps (one H200; defaults,
# algo.critic_update=selected, algo.actor_critics=previous; docs/bench/gpu-2026-12-21-s36/sweeps/)
# evaluated on this 2-core CPU as a user would: every run on the seen ellipse, the unseen s_curve,
# square and triangle, and under 0-40 N disturbances, 100 episodes each, fixed evaluation seeds.
# OUT (default /tmp/eval36) must not exist; its eval.json and figures are what docs/results.md cites.
cd "$(dirname "$0")/../../.."
S=docs/bench/gpu-2026-12-21-s36/sweeps
/usr/bin/time -v python3 evaluate.py --run $S/default --run $S/selected --run $S/previous --no-progress \
    --out ${OUT:-/tmp/eval36} 2>&1 | grep -v "Failed to import \(mujoco_\)\?warp"
