# session 15, this 2-core CPU, no GPU: does sending the products to cuBLAS(Lt) instead of Triton shorten
# each update's kernel chain (a layer's bias and relu fused into the product's epilogue)? The same
# deviceless compile for an H100 as unroll.sh, the default and algo.actor_critics=previous, under three
# XLA_FLAGS settings (gpu_graphs adds its flags to these).
#   PLUG=/path/to/jax-cuda12-plugin-site bash docs/bench/cpu-2026-12-18-s15/cublaslt.sh
for f in "--xla_gpu_enable_triton_gemm=false" "--xla_gpu_enable_triton_gemm=false --xla_gpu_enable_cublaslt=true" \
         "--xla_gpu_enable_triton_gemm=false --xla_gpu_enable_cublaslt=true --xla_gpu_dot_merger_threshold_mb=0"; do
  echo "== $f"
  XLA_FLAGS="$f" PYTHONPATH=${PLUG:?set PLUG to a folder holding jax_plugins/xla_cuda12}:$PWD python benchmarks/program_size.py \
    --gpu-target benchmarks/h100_target.txtpb --variant u1 --variant p1:algo.actor_critics=previous 2>&1 | grep -E "^ +(variant|u1|p1) "
done
