# Session 41: the paper's S-curve comparison at paper scale, C-MSAC against MSAC over seeds S
# (default [0,1,2,3]), each a vmapped sweep of configs/paper_scurve_*.yaml, with session 12's
# seeds.sh; each run's best/ actor (train.keep_best) comes back with its final one. Then, in what
# is left of T seconds (default 590), calls/grad_precision.py: the Pallas kernels' and XLA's own
# gradients against the "highest"-precision reference. Outputs: $OUT/cmsac_scurve.tgz,
# $OUT/msac_scurve.tgz, $OUT/r.tgz, $OUT/gpu.txt, $OUT/grad_precision.{txt,json}.
t0=$(date +%s); T=${T:-590}
S=${S:-[0,1,2,3]} L=$(( T - 45 )) bash docs/bench/gpu-2026-12-15-s12/calls/seeds.sh \
  cmsac_scurve:configs/paper_scurve_cmsac.yaml msac_scurve:configs/paper_scurve_msac.yaml
left=$(( T - 5 - $(date +%s) + t0 ))
export PYTHONPATH=/tmp/site:$PWD PYTHONUNBUFFERED=1
(( left > 20 )) && timeout $left python3 docs/bench/gpu-2026-12-24-s41/calls/grad_precision.py $OUT/grad_precision.json 2>&1 \
  | grep -v "import warp\|mujoco_warp" | tee $OUT/grad_precision.txt
echo "call total $(( $(date +%s) - t0 )) s"
