# Session 38: how long evaluate.py takes to refuse a --step that a run lacks, at a commit C (default:
# HEAD), in a worktree of it, on a stand-in run folder (configs/smoke.yaml as its config.yaml, one
# checkpoint folder named 800: the refusal reads no more). Three tries each, wall seconds.
#   bash docs/bench/cpu-2026-12-22-s38/refusal_time.sh 6446ddd   # before the change
#   bash docs/bench/cpu-2026-12-22-s38/refusal_time.sh d98f5ae   # after it
C=${1:-HEAD}; W=/tmp/refusal-$C; R=/tmp/refusal-run-$C; rm -rf $W $R /tmp/refusal-out-$C
git worktree add -q $W $C && mkdir -p $R/checkpoints/800 && cp configs/smoke.yaml $R/config.yaml || exit
cd $W && for i in 1 2 3; do
  s=$(date +%s.%N)
  python3 evaluate.py --run $R --step 7 --out /tmp/refusal-out-$C > /dev/null 2> /tmp/refusal-$C.err
  rc=$?; e=$(date +%s.%N)
  echo "$C try $i: rc $rc, $(python3 -c "print(round($e - $s, 2))") s: $(grep -o 'error: --step 7: [^;.]*' /tmp/refusal-$C.err | head -1)"
done
cd - > /dev/null && git worktree remove --force $W && rm -rf $R
