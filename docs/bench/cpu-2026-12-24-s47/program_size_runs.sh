# The update program of one run and of 16 runs vmapped (as a sweep's program runs them), compiled on this CPU
# for an H100 it does not have (no autotuning), counted: kernels and the longest chain in the update scan's body,
# and each product's output shape (from the optimized HLO). Needs jax's CUDA plugin (README):
#   pip install --target /tmp/cudaplug --no-deps jax-cuda12-plugin==0.10.2 jax-cuda12-pjrt==0.10.2
# bash docs/bench/cpu-2026-12-24-s47/program_size_runs.sh > docs/bench/cpu-2026-12-24-s47/program_size_runs.txt
d=$(mktemp -d)
for r in 1 16; do
  PYTHONPATH=/tmp/cudaplug python3 benchmarks/program_size.py --config configs/paper_ellipse_cmsac.yaml \
    --gpu-target benchmarks/h100_target.txtpb --runs $r --hlo-dir $d/r$r 2>&1 | grep -v warp | tail -3
  echo "products (output shape, op):"
  zcat $d/r$r/default.hlo.txt.gz | grep 'kind=kCustom' | grep gemm \
    | sed -E 's/^\s*%([^ ]+) = ([^ ]+) fusion\(([^)]*)\).*op_name="([^"]*)".*/  \2  \4/; s#jit\(<lambda>\)/##; s#while/body/closed_call/##'
done
rm -rf $d
