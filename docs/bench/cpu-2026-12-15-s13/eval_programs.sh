# session 13, this CPU: evaluate.py on two runs of one config (a smoke run and a copy without its last checkpoint),
# the code before the runs shared their evaluation programs (631d244, in /tmp/eval_base) against this code, each
# process with an empty compilation cache: wall time of the whole command, compiling included
d=docs/bench/cpu-2026-12-15-s13; export MUJOCO_GL=egl JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=1
rm -rf /tmp/eval_base /tmp/ev /tmp/evc; mkdir -p /tmp/eval_base /tmp/ev/earlier; git archive 631d244 | tar -x -C /tmp/eval_base
JAX_COMPILATION_CACHE_DIR=/tmp/evc/train python train.py --config configs/smoke.yaml --out /tmp/ev/smoke --no-progress 2>&1 | tail -1
cp -r /tmp/ev/smoke /tmp/ev/earlier/smoke; rm -rf /tmp/ev/earlier/smoke/checkpoints/1600
args="--run /tmp/ev/smoke --run /tmp/ev/earlier/smoke --trajectories ellipse,square --episodes 6 --disturbance 0,10 --video --no-progress"
for code in before now before_again now_again; do
  dir=$PWD; [[ $code == before* ]] && dir=/tmp/eval_base
  t0=$(date +%s.%N)
  (cd $dir && JAX_COMPILATION_CACHE_DIR=/tmp/evc/$code PYTHONPATH=$dir python evaluate.py $args --out /tmp/ev/out_$code 2>&1 | grep -E "^wrote|^  [0-9]")
  echo "$code: $(python -c "print(round($(date +%s.%N) - $t0, 1))") s"
done
