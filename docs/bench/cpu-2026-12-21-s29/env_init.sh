# session 29: the env's first build in a fresh process (mostly the eager ops of its fallback state compiling one by
# one), before (3672404, an archive in /tmp/init_old) and after its fallback path became one jitted call; each row
# its own process, interleaved, three rounds. Run from the repository root: bash docs/bench/cpu-2026-12-21-s29/env_init.sh
root=$PWD; old=/tmp/init_old
rm -rf $old && mkdir -p $old && git archive 3672404 | tar -x -C $old
probe='import time, jax; from envs.tray_balance import TrayBalance as T
for arg in ("ellipse", "square", ("ellipse", "square", "triangle")):
    t = time.perf_counter(); e = T(arg); jax.block_until_ready(e._fallback); print(f"{str(arg):34s} {time.perf_counter() - t:5.2f} s")'
for round in 1 2 3; do
  for side in old new; do
    dir=$root; [[ $side == old ]] && dir=$old
    echo "== $side, round $round"
    (cd $dir && PYTHONPATH=$dir python3 -c "$probe" 2>&1 | grep -v -i warp)
  done
done
