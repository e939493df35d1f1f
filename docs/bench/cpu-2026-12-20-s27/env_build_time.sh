#!/usr/bin/env bash
# Session 27: seconds that envs.make("tray_balance") takes in a fresh process, imports apart, at the
# commit before the observation size came from jax.eval_shape (75af736) and at the one after (ec86314),
# alternated three times, each from its own worktree. Run from the repo root.
set -euo pipefail
for c in 75af736 ec86314; do rm -rf /tmp/s27_env_$c; git worktree add -q --detach /tmp/s27_env_$c $c; done
for i in 1 2 3; do
  for c in 75af736 ec86314; do
    (cd /tmp/s27_env_$c && python3 -c "
import time, envs.tray_balance, envs
t = time.perf_counter(); envs.make('tray_balance'); print('$c', 'make', round(time.perf_counter() - t, 2), 's')" 2>&1 | grep make)
  done
done
for c in 75af736 ec86314; do git worktree remove --force /tmp/s27_env_$c; done
