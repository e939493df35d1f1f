# session 14, this CPU: evaluate.py before (926132a: one program per trajectory family, and one for the
# robustness sweep) and after (one program per run's env and networks: every path and magnitude at once), each
# process with an empty compilation cache, on two smoke runs of one config (the test fixture's pair: the run and
# a copy without its last checkpoint). Prints each command's wall time and whether the two eval.json agree.
set -e
root=$(cd "$(dirname "$0")/../../.." && pwd); W=/tmp/evalbench; rm -rf $W; mkdir -p $W/old
git -C $root archive 926132a | tar -x -C $W/old
export MUJOCO_GL=egl
cd $root && JAX_COMPILATION_CACHE_DIR=$W/c0 python train.py --config configs/smoke.yaml --out $W/runs/smoke --no-progress >/dev/null 2>&1
cp -r $W/runs/smoke $W/runs/early && rm -rf $W/runs/early/checkpoints/1600
ev() {  # name, code dir, evaluate.py args...
  local name=$1 dir=$2; shift 2; local t0=$(date +%s.%N)
  (cd $dir && PYTHONPATH=$dir JAX_COMPILATION_CACHE_DIR=$W/c-$name python evaluate.py --run $W/runs/smoke \
    --run $W/runs/early --out $W/$name --no-progress "$@" > $W/$name.log 2>&1)
  printf "%-22s %6.1f s  %s\n" $name $(echo "$(date +%s.%N) - $t0" | bc) "$(grep -o '([0-9]* evaluation program[^:]*' $W/$name.log)"
}
test_args=(--trajectories ellipse,square --episodes 6 --disturbance 0,10 --video)
ev test_old $W/old "${test_args[@]}"
ev test_new $root "${test_args[@]}"
ev test_new_160x120 $root "${test_args[@]}" --video-size 160x120
ev defaults_old $W/old --episodes 20
ev defaults_new $root --episodes 20
for pair in "test_old test_new" "test_old test_new_160x120" "defaults_old defaults_new"; do
  set -- $pair; python $root/docs/bench/cpu-2026-12-15-s14/compare_evals.py $W/$1/eval.json $W/$2/eval.json
done
