# Session 39, at a commit C (default: HEAD), in a worktree of it, on this CPU:
#  1. a damaged-checkpoint resume: configs/smoke.yaml killed (SIGKILL) once env step 1200 is
#     written, that step's state files cut to half their size (as tests/test_train.py does), then
#     `--resume`: the tracebacks and "Event loop is closed" lines on its stderr, and its exit status;
#  2. evaluate.py on a run that has just started (config.yaml, an empty checkpoints/): how long
#     the refusal takes, three tries, wall seconds, and its first words.
#   bash docs/bench/cpu-2026-12-23-s39/damaged_and_empty.sh 1ab6564   # before the session
#   bash docs/bench/cpu-2026-12-23-s39/damaged_and_empty.sh 5fb41e9   # after it
C=${1:-HEAD}; W=/tmp/damaged-$C; R=/tmp/damaged-run-$C; E=/tmp/empty-run-$C
rm -rf $W $R $E /tmp/empty-out-$C
git worktree add -q $W $C && mkdir -p $E/checkpoints && cp configs/smoke.yaml $E/config.yaml && touch $E/metrics.jsonl || exit
cd $W && export MUJOCO_GL=egl
CMSAC_KILL_AT_STEP=1200 python3 train.py --config configs/smoke.yaml --out $R --no-progress > /dev/null 2>&1
python3 - $R <<'PY'
import os, sys
for root, _, files in os.walk(os.path.join(sys.argv[1], "checkpoints", "1200", "state")):
    for f in files:
        p = os.path.join(root, f)
        if os.path.getsize(p) > 0 and not f.startswith("_"):
            with open(p, "r+b") as fh:
                fh.truncate(os.path.getsize(p) // 2)
PY
python3 train.py --out $R --resume --no-progress > /dev/null 2> /tmp/damaged-$C.err; rc=$?
echo "$C damaged resume: rc $rc, $(grep -c 'Traceback' /tmp/damaged-$C.err) 'Traceback' and" \
     "$(grep -c 'Event loop is closed' /tmp/damaged-$C.err) 'Event loop is closed' lines," \
     "resuming line whole: $(grep -cE '^resuming .* from env step 800$' /tmp/damaged-$C.err)"
for i in 1 2 3; do
  s=$(date +%s.%N)
  python3 evaluate.py --run $E --out /tmp/empty-out-$C > /dev/null 2> /tmp/empty-$C.err
  rc=$?; e=$(date +%s.%N)
  echo "$C empty run, try $i: rc $rc, $(python3 -c "print(round($e - $s, 2))") s: $(grep -o 'error: [^:]*:' /tmp/empty-$C.err | head -1)"
done
cd - > /dev/null && git worktree remove --force $W && rm -rf $R $E
