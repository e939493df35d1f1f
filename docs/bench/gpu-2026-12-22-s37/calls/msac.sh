# Session 37: the MSAC side of the paper comparison, an 8-seed sweep of configs/paper_ellipse_msac.yaml
# in one vmapped program (seeds 0-7, as session 36's C-MSAC default sweep), with session 12's seeds.sh
# (at most 450 s). On an H100 the call then runs session 35's refresh.sh (the env against plain
# mjx.step under the concurrent graphs, the compile, the profile) in what is left of 575 s: those
# figures were last measured on an H200; T (default 575) caps the whole call. Outputs: $OUT/msac.tgz, $OUT/r.tgz, $OUT/refresh.tgz.
t0=$(date +%s)
S=[0,1,2,3,4,5,6,7] L=450 bash docs/bench/gpu-2026-12-15-s12/calls/seeds.sh msac:configs/paper_ellipse_msac.yaml
if grep -q H100 $OUT/gpu.txt; then
  L=$(( ${T:-575} - $(date +%s) + t0 )) bash docs/bench/gpu-2026-12-21-s35/calls/refresh.sh
  tar czf $OUT/refresh.tgz -C $OUT refresh && rm -rf $OUT/refresh
fi
echo "call total $(( $(date +%s) - t0 )) s"
