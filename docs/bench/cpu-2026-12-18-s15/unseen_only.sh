# session 15, this 2-core CPU: a run trained on the ellipse (the smoke config) evaluated on an unseen
# path alone, with two disturbance magnitudes; prints what evaluate.py wrote and its tables.
set -e
rm -rf /tmp/unseen-run /tmp/unseen-eval
python train.py --config configs/smoke.yaml --out /tmp/unseen-run > /dev/null 2>&1
python evaluate.py --run /tmp/unseen-run --trajectories square --disturbance 0,2 --episodes 4 --out /tmp/unseen-eval \
  --no-progress 2>&1 | grep -v "warp\|absl"
ls /tmp/unseen-eval
cat /tmp/unseen-eval/eval.md
