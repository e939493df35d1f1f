# session 15, this 2-core CPU, no GPU: does unrolling the update scan shorten the chain of kernels
# each update runs? The program is compiled for an H100 (benchmarks/h100_target.txtpb, through the
# CUDA plugin's compiler, jax-cuda12-plugin 0.10.2 on PYTHONPATH) and its HLO counted by
# benchmarks/program_size.py; the default learner and algo.actor_critics=previous, each with the
# update scan unrolled 1 and 2 times. Run from the project root:
#   PLUG=/path/to/jax-cuda12-plugin-site bash docs/bench/cpu-2026-12-18-s15/unroll.sh
PYTHONPATH=${PLUG:?set PLUG to a folder holding jax_plugins/xla_cuda12}:$PWD python benchmarks/program_size.py \
  --gpu-target benchmarks/h100_target.txtpb --variant u1 --variant u2:train.update_unroll=2 \
  --variant p1:algo.actor_critics=previous --variant p2:algo.actor_critics=previous,train.update_unroll=2 \
  --out docs/bench/cpu-2026-12-18-s15/unroll.json
