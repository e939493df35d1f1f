# Session 42: benchmarks/update_parts.py on this 2-core CPU at the default config's sizes (the
# parts of one update, each alone; the update first and again last, for the machine's drift).
# Output: update_parts.txt and update_parts.json beside this script.
cd "$(dirname "$0")/../../.." && here=docs/bench/cpu-2026-12-24-s42
python3 benchmarks/update_parts.py --config configs/default.yaml --batch-sizes 128 --updates 300 \
  --parts update,no_select,select,critic,actor,sample,update --chain 16 --out $here/update_parts.json 2>&1 \
  | grep -v "import warp\|mujoco_warp" | tee $here/update_parts.txt
