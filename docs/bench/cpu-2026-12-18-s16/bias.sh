# session 16, this 2-core CPU, no GPU: where the chain's bias adds come from, and three changes to the
# networks (the first two keep their values), tried on copies of HEAD (not landed), compiled for an H100 on this CPU
# (program_size.py --gpu-target), the default and algo.actor_critics=previous, at XLA's defaults and with
# the dot merger off:
#   relu_output_mask.patch: the relu's gradient masked by its output, so the backward pass needs only the
#     activation (a custom_vjp; the same values and gradients);
#   bias_in_first_product.patch: every MLP's first layer as [x, 1] @ [W; b] (the same params);
#   bias_in_first_kernel.patch: the critics' first layer without a bias, its input's last column ones, so that
#     the kernel's last row is the bias (a prototype for counting kernels only: it changes the critics' param
#     layout, and their first kernel's last row is initialised as the rest of the kernel, not as a zero bias).
# Then fresh_bias_micro.py, a small stand-in for the actor loss's pass through the updated critics.
#   PLUG=/path/to/jax-cuda12-plugin-site bash docs/bench/cpu-2026-12-18-s16/bias.sh
d=$PWD/docs/bench/cpu-2026-12-18-s16; export PYTHONPATH=${PLUG:?set PLUG to a folder holding jax_plugins/xla_cuda12}
for code in head relu bias kernel; do rm -rf /tmp/bias_$code; mkdir -p /tmp/bias_$code; git archive HEAD | tar -x -C /tmp/bias_$code; done
(cd /tmp/bias_relu && patch -s -p1 < $d/relu_output_mask.patch)
(cd /tmp/bias_bias && patch -s -p1 < $d/bias_in_first_product.patch)
(cd /tmp/bias_kernel && patch -s -p1 < $d/bias_in_first_kernel.patch)
for flags in "" --xla_gpu_dot_merger_threshold_mb=0; do
  echo "== XLA_FLAGS=$flags"
  for code in head relu bias kernel; do
    (cd /tmp/bias_$code && XLA_FLAGS=$flags PYTHONPATH=$PLUG:$PWD python benchmarks/program_size.py --gpu-target \
      benchmarks/h100_target.txtpb --variant $code --variant ${code}_previous:algo.actor_critics=previous) 2>&1 \
      | grep -E "^ +(variant|$code|${code}_previous) " | { [[ $code == head ]] && cat || grep -v "^ *variant"; }
  done
done
PYTHONPATH=$PLUG:$PWD python $d/fresh_bias_micro.py fresh stale_bias fresh_barrier 2>&1 | grep -v -iE "warp|cuda|absl"
