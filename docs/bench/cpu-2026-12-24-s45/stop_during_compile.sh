#!/usr/bin/env bash
# How long train.py takes to exit after a Ctrl-C (SIGINT) or a SIGTERM that lands while it compiles:
# configs/default.yaml into a fresh run folder, with the compilation cache off (so the compile is cold and
# takes about a minute on this 2-core CPU), the signal sent 22 s after the start.
#   bash docs/bench/cpu-2026-12-24-s45/stop_during_compile.sh [TREE]
# TREE: the checkout whose train.py runs (default: this one), e.g. a `git worktree` of an older commit;
# its own cmsac_jax is imported (the script's folder comes first on sys.path).
set -u
tree=$(realpath "${1:-$(dirname "$0")/../../..}")
export CMSAC_COMPILE_CACHE=off
# a shell script's background job inherits SIGINT ignored, and Python keeps it so: restore the default
launch='import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execvp(sys.argv[1], sys.argv[1:])'
for sig in INT TERM; do
  out=$(mktemp -d)/run
  python3 -c "$launch" python3 "$tree/train.py" --out "$out" --no-progress > "$out.log" 2>&1 &
  pid=$!
  sleep 22
  kill -$sig $pid
  t0=$(date +%s.%N)
  wait $pid; rc=$?
  t1=$(date +%s.%N)
  compiled=$(grep -c "^compiled\|^loaded" "$out.log")
  printf '%s (%s): SIG%s at 22 s, exit %s after %.2f s; compile finished first: %s; last line: %s\n' \
    "$(git -C "$tree" rev-parse --short HEAD)" "$tree" $sig $rc "$(echo "$t1 - $t0" | bc)" \
    "$([ "$compiled" -gt 0 ] && echo yes || echo no)" "$(grep -v warp "$out.log" | tail -1)"
done
