#!/usr/bin/env bash
# How long evaluate.py takes to exit after a Ctrl-C (SIGINT) or a SIGTERM that lands while it compiles or
# runs its evaluation program: a smoke run (trained once into WORK), evaluated with the compilation cache off,
# the signal sent AT seconds after the start (default 20: inside the compile on this 2-core CPU).
#   bash docs/bench/cpu-2026-12-24-s46/stop_evaluate.sh [TREE] [WORK] [AT]
# TREE: the checkout whose evaluate.py runs (default: this one), e.g. a `git worktree` of an older commit.
set -u
tree=$(realpath "${1:-$(dirname "$0")/../../..}")
work=${2:-/tmp/stop_evaluate}; at=${3:-20}
mkdir -p "$work"
[ -d "$work/smoke" ] || python3 "$tree/train.py" --config "$tree/configs/smoke.yaml" --out "$work/smoke" --no-progress \
  > "$work/train.log" 2>&1 || exit
export CMSAC_COMPILE_CACHE=off
# a shell script's background job inherits SIGINT ignored, and Python keeps it so: restore the default
launch='import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execvp(sys.argv[1], sys.argv[1:])'
for sig in INT TERM; do
  out=$(mktemp -d)/eval
  python3 -c "$launch" python3 "$tree/evaluate.py" --run "$work/smoke" --out "$out" --no-progress > "$out.log" 2>&1 &
  pid=$!
  sleep "$at"
  kill -$sig $pid
  t0=$(date +%s.%N)
  wait $pid; rc=$?
  t1=$(date +%s.%N)
  printf '%s: SIG%s at %s s, exit %s after %.2f s; folder left: %s; last line: %s\n' \
    "$(git -C "$tree" rev-parse --short HEAD)" $sig "$at" $rc "$(echo "$t1 - $t0" | bc)" \
    "$([ -e "$out" ] && echo yes || echo no)" "$(grep -v warp "$out.log" | tail -1)"
done
