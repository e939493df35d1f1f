# Session 38: the checkpoint race (Checkpointer.steps re-reading the folder while a save is in
# flight), on this 2-core CPU: the smoke config trained to 12,000 env steps (30 checkpoints,
# train.keep_checkpoints=5) at a commit C (default: HEAD), in a worktree of it. Prints orbax's
# "Unable to find the step ... for deletion" warnings, tracebacks, and the checkpoints left.
#   bash docs/bench/cpu-2026-12-22-s38/race.sh 6446ddd   # before the fix
#   bash docs/bench/cpu-2026-12-22-s38/race.sh 0fe5a5a   # after it
C=${1:-HEAD}; W=/tmp/race-$C; rm -rf $W /tmp/race-run-$C
git worktree add -q $W $C && cd $W || exit
python3 train.py --config configs/smoke.yaml --set train.total_env_steps=12000 --out /tmp/race-run-$C --no-progress > /tmp/race-$C.log 2>&1
echo "$C: rc $? warnings $(grep -c 'Unable to find' /tmp/race-$C.log) tracebacks $(grep -c Traceback /tmp/race-$C.log) checkpoints $(ls /tmp/race-run-$C/checkpoints | tr '\n' ' ')"
cd - > /dev/null && git worktree remove --force $W
