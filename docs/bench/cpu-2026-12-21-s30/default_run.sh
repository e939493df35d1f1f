# session 30: what `python train.py` (configs/default.yaml, seed 0) shows on this CPU, for the README's
# "What to expect": one run of the current code (its metrics.jsonl kept here as default_metrics.jsonl),
# then the same figures from the default-config runs committed by earlier sessions, for the spread.
set -e; d=docs/bench/cpu-2026-12-21-s30; w=$(mktemp -d)
t0=$(date +%s.%N)
python3 train.py --out $w/run --no-progress 2>&1 | grep -E "^(compiled|loaded|done)"
echo "command wall: $(python3 -c "print(f'{$(date +%s.%N) - $t0:.1f} s')")"
cp $w/run/metrics.jsonl $d/default_metrics.jsonl; rm -rf $w
python3 - $d/default_metrics.jsonl docs/bench/cpu-2026-12-18-s21/plain_metrics.jsonl \
  docs/bench/cpu-2026-12-20-s26/plain_metrics.jsonl docs/bench/cpu-2026-12-14-s8/default_updated_seed0.jsonl <<'PY'
import json, sys
keys = ("eval/lift_reward", "eval/episode_length", "J/phase0", "eval/target_reward")
for path in sys.argv[1:]:
    rows = [json.loads(l) for l in open(path) if l.strip()]
    first = {k: next((r[k] for r in rows if k in r), None) for k in keys}
    last, best = rows[-1], {k: max(r.get(k, float("-inf")) for r in rows) for k in keys}
    print(path, f"({rows[-1]['env_steps']} env steps, training loop {rows[-1]['wall_s']:.1f} s)")
    for k in keys:
        print(f"  {k}: first {first[k]:.3g}, last {last.get(k, float('nan')):.3g}, highest {best[k]:.3g}")
PY
