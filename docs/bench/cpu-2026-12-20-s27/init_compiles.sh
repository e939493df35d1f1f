#!/usr/bin/env bash
# Session 27: the test files whose tests init networks outside a compiled program, at the commit
# before Networks.init_actor/init_critic were jitted (edd52aa) and at the one that jits them
# (b05a437), one after the other, each from its own worktree with an empty compilation cache.
# Run from the repo root; prints each commit's pytest summary line.
set -euo pipefail
for c in edd52aa b05a437; do
  d=/tmp/s27_init_$c; rm -rf $d; git worktree add -q --detach $d $c
  (cd $d && JAX_COMPILATION_CACHE_DIR=$d/.jc timeout 900 python3 -m pytest -q -p no:cacheprovider \
     tests/test_fused_mlp.py tests/test_losses.py tests/test_phases.py 2>&1 | tail -1 | sed "s/^/$c: /")
  git worktree remove --force $d
done
