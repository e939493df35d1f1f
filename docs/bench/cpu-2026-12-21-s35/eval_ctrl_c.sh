# Session 35: Ctrl-C (SIGINT) at 20-21.5 s into `python evaluate.py` on the smoke run, on this
# 2-core CPU, eight stops each way: through Python's own exit (the entry point before session 35,
# `sys.exit(main())`), and through evaluate.py as it is (os._exit after a Ctrl-C). Each stop prints
# the exit status: 130 is a clean Ctrl-C, 139 a segfault. Every stop starts from a copy of the
# training's compilation cache, without the evaluation program, so it lands in that program's compile.
#   bash docs/bench/cpu-2026-12-21-s35/eval_ctrl_c.sh [WORKDIR]
cd "$(dirname "$0")/../../.."
w=${1:-/tmp/eval_ctrl_c}; mkdir -p $w
export MUJOCO_GL=egl
[ -d $w/smoke ] || JAX_COMPILATION_CACHE_DIR=$w/cache python3 train.py --config configs/smoke.yaml --out $w/smoke \
  --no-progress > $w/train.log 2>&1 || exit
old='import sys; sys.argv[0] = "evaluate.py"; sys.path.insert(0, "."); import evaluate; sys.exit(evaluate.main())'
for way in before now; do
  echo -n "$way:"
  for t in 20 20.5 21 21.5 20 20.5 21 21.5; do
    rm -rf $w/ev $w/evcache; cp -r $w/cache $w/evcache
    if [ $way = before ]; then cmd=(python3 -c "$old"); else cmd=(python3 evaluate.py); fi
    JAX_COMPILATION_CACHE_DIR=$w/evcache timeout --preserve-status -s INT $t "${cmd[@]}" --run $w/smoke --episodes 4 --out $w/ev --no-progress > $w/ev.log 2>&1
    rc=$?; echo -n " $rc"; [ -e $w/ev ] && echo -n "(folder left)"
  done
  echo
done
