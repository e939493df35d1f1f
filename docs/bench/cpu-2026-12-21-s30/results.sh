# session 30: docs/results.md's CPU sections from the current code, on this 2-core CPU. The default config
# (C-MSAC) and the same with algo.name=msac, each trained at seed 0, then both evaluated in one command
# (20 episodes per path and magnitude, one video per run and path). Kept here (results/): each run's
# metrics.jsonl and summary, the evaluation's eval.md, eval.json and plots; a frame of the C-MSAC run's
# ellipse video. Each command's wall time is printed.
set -e; d=docs/bench/cpu-2026-12-21-s30/results; w=${W:-$(mktemp -d)}; mkdir -p $d
timed() { local t0=$(date +%s.%N); "$@" 2>&1 | grep -E "^(compiled|loaded|done|wrote|error)" || true
          echo "  wall: $(python3 -c "print(f'{$(date +%s.%N) - $t0:.1f} s')")  ($*)"; }
timed python3 train.py --out $w/default-cpu --no-progress
timed python3 train.py --set algo.name=msac --out $w/default-cpu-msac --no-progress
timed python3 evaluate.py --run $w/default-cpu --run $w/default-cpu-msac --episodes 20 --video --no-progress --out $w/cpu-compare
for r in default-cpu default-cpu-msac; do
  cp $w/$r/metrics.jsonl $d/$r-metrics.jsonl; cp $w/$r/summary.json $d/$r-summary.json
done
cp $w/cpu-compare/*.md $w/cpu-compare/*.json $w/cpu-compare/*.png $d/
ls $w/cpu-compare
python3 - $w/cpu-compare/default-cpu-ellipse.mp4 $d/default-cpu-frame.png <<'PY'
import sys, imageio.v3 as iio
frames = iio.imread(sys.argv[1])  # (T, H, W, 3)
iio.imwrite(sys.argv[2], frames[min(150, len(frames) - 1)])
print("frame 150 of", len(frames), "->", sys.argv[2])
PY
