# Session 46's first GPU call (carry .whl; timeout 590):
# 1-2. session 45's calls/next.sh as prepared: evaluate.py --video on the GPU machine with the EGL fix, then
#      the sweep's scaling with five timed chunks a row (TV/TE/TS as there).
# 3.   Where a sweep's scaling goes: profile_step.py's env step, updates and whole iteration at the sweep rows'
#      sizes (256 envs a run, chunks of 20, a 200,000-row buffer), for 1 run and for 16 runs vmapped
#      (`--runs`, new this session), in one process each.
bash docs/bench/gpu-2026-12-24-s45/calls/next.sh
export PYTHONPATH=/tmp/site:$PWD PYTHONUNBUFFERED=1
for r in 1 16; do
  timeout ${TP:-80} python3 benchmarks/profile_step.py --config configs/paper_ellipse_cmsac.yaml --runs $r \
    --parts env_step,act,replay_insert,updates --iterations 20 \
    --set train.chunk_iterations=20 --set train.num_envs=256 --set train.buffer_capacity=200000 \
    --out $OUT/profile_runs$r.json 2>&1 | grep -v "import warp\|mujoco_warp" | tee $OUT/profile_runs$r.log
done
