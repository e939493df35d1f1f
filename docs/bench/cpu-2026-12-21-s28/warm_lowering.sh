# session 28: a warm start of the smoke config on this CPU. One train.py run fills (or finds) the compilation
# cache, a second (another folder) loads from it as a user's rerun would, and a third lowers and
# compiles the programs one by one (warm_lowering.py). Then the same under cProfile, whose
# cumulative seconds for the env step's traces and for vmap batching the jitted step are printed.
set -e; d=docs/bench/cpu-2026-12-21-s28; w=$(mktemp -d); c=configs/smoke.yaml
python3 train.py --config $c --out $w/a --no-progress 2>&1 | grep -E "^(loaded|compiled)"
python3 train.py --config $c --out $w/b --no-progress 2>&1 | grep -E "^(loaded|compiled)"
python3 $d/warm_lowering.py $w/c --config $c --no-progress 2>&1 | grep -E "^  |^(loaded|compiled)"
python3 -m cProfile -o $w/prof $d/warm_lowering.py $w/d --config $c --no-progress 2>&1 | grep -E "^  "
python3 - $w/prof <<'PY'
import io, pstats, sys
s = io.StringIO(); pstats.Stats(sys.argv[1], stream=s).sort_stats("cumulative").print_stats()
for line in s.getvalue().splitlines():
    if any(k in line for k in ("jit_lower)", "tray_balance.py:334(step)", "_pjit_batcher")):
        print("  cProfile:", " ".join(line.split()))
PY
rm -rf $w
