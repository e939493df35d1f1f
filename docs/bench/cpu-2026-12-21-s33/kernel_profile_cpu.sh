# session 33: kernel_profile.py on this CPU, before (commit 81fce35's copy) and after the change that counts
# only the thunks that hold no other; smoke config, 3 repeats, same process order.
cd "$(git rev-parse --show-toplevel)/benchmarks"
git show 81fce35:benchmarks/kernel_profile.py > /tmp/kernel_profile_before.py
for v in /tmp/kernel_profile_before.py kernel_profile.py; do
  echo "== $v"
  PYTHONPATH=$PWD timeout 300 python3 $v --config ../configs/smoke.yaml --repeats 3 --top 5 2>&1 | grep -v warp | tail -9
done
