# session 29: two refusals of train.py, before (3672404, an archive in /tmp/refuse_old) and after this session's
# sweep changes, each in its own process: (1) a sweep's --resume that changes its seed axis; (2) the paper's
# C-MSAC vs MSAC sweep over 16 seeds, refused for memory on this machine, and whether it left its folder behind.
# Run from the repository root: bash docs/bench/cpu-2026-12-21-s29/refusals.sh
root=$PWD; old=/tmp/refuse_old; w=/tmp/refuse_w
rm -rf $old $w && mkdir -p $old $w && git archive 3672404 | tar -x -C $old
python3 -c "import sys; sys.path.insert(0, '$root')
from cmsac_jax import config as c
open('$w/config.yaml', 'w').write(c.dump(c.load('$root/configs/smoke.yaml', ['sweep.seed=[0,1]'])))"
seeds='sweep.seed=[0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15]'
for side in old new; do
  dir=$root; [[ $side == old ]] && dir=$old
  mkdir -p $w/$side && cp $w/config.yaml $w/$side/
  echo "== $side"
  s=$(date +%s.%N)
  (cd $dir && PYTHONPATH=$dir python3 train.py --out $w/$side --resume --set 'sweep.seed=[0,1,2]' --no-progress 2>&1 \
    | grep -v -i warp | grep -o "error: --resume: [^(]*" | head -1)
  python3 -c "import sys; print('  resume refusal: %.2f s' % (float(sys.argv[2]) - float(sys.argv[1])))" $s $(date +%s.%N)
  s=$(date +%s.%N)
  (cd $dir && PYTHONPATH=$dir python3 train.py --config configs/sweep_seeds_ellipse.yaml --set "$seeds" --out $w/big-$side \
    --no-progress 2>&1 | grep -o "error: the run needs about [0-9.]* GiB")
  python3 -c "import sys; print('  memory refusal: %.2f s' % (float(sys.argv[2]) - float(sys.argv[1])))" $s $(date +%s.%N)
  echo "  left behind: $(ls $w/big-$side 2>/dev/null | tr '\n' ' ' || true)"
done
