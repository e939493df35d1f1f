#!/usr/bin/env bash
# Speed levers measured, not assumed: each variant in its own process on the same machine,
# against the default in the same call. Results land in $1. LEVERS (default "env updates")
# picks which groups run: "env", "updates" (the default and bfloat16, about 2 minutes),
# "updates_more" (session 3 and 4 rows that did not pay: unrolling, cuBLAS, cuBLASLt, command
# buffers), "graphs" (the update under the default CUDA graphs with concurrent scheduling,
# cmsac_jax/gpu_graphs.py, against XLA's serial defaults, unrolled into the graph, and with the
# actor step against the previous critics), "loop" (the real chunk, the evaluation and the env
# step, graphs on and off), "kernels" (the networks' passes as Pallas kernels,
# cmsac_jax/fused_mlp.py, in the update and the real chunk), "flags" (XLA GPU flags one at a
# time: programmatic dependent launch, the latency-hiding scheduler, fusion options; session
# 10: the dot merger alone mixed, the others within the machine's noise, four together 1.04x),
# "flags2" (session 42: cuDNN GEMM fusions; run in session 43 on an H200, 0.97-0.99x; the two
# Triton flags it also named are unknown to jax 0.11's XLA, which stops at an unknown flag),
# "together" (the four flags, bfloat16 and the previous critics at once; not yet run), "bytes"
# (the programs that move fewer bytes for the same numbers: XLA's dot merger off and
# algo.critic_inputs=per_critic_selected, together the default since session 49, against each
# alone and session 48's default) and "tiling" (the exhaustive Triton tiling search; it compiles
# for minutes, so set UPD_TIMEOUT=300). Every row runs under the default graphs unless it says
# CMSAC_GPU_GRAPHS=off or names one of their flags in XLA_FLAGS, and with the dot merger off
# (gpu_graphs.PROGRAM_FLAGS, since session 49; rows measured before it had the merger on) unless
# it names the merger's flag.
#   bash benchmarks/levers.sh runs/levers
#   LEVERS=updates bash benchmarks/levers.sh runs/levers
set -uo pipefail
out=$(realpath -m "${1:-runs/levers}")
cd "$(dirname "$0")/.."
mkdir -p "$out"
export PYTHONUNBUFFERED=1
paper=configs/paper_ellipse_cmsac.yaml
groups=${LEVERS:-env updates}
# while loops and conds in the CUDA graphs, without gpu_graphs.py's concurrent scheduling
while_graphs="--xla_gpu_enable_command_buffer=FUSION,CUBLAS,CUBLASLT,CUSTOM_CALL,CUDNN,CONDITIONAL,WHILE --xla_gpu_graph_min_graph_size=1"
assignments() {  # option for config keys, then the variant's NAME=value (upper case: an
  # environment variable) and key=value (a config key) into the caller's envs and sets
  local opt=$1 s; shift
  sets=() envs=()
  for s in "$@"; do
    if [[ ${s%%=*} == [[:upper:]]* ]]; then envs+=("$s"); else sets+=("$opt" "$s"); fi
  done
}
envb() {  # name, then env parameters (solver_iterations=4) or environment variables
  local name=$1 sets envs; shift
  echo "== env: $name"
  assignments --env-set "$@"
  env "${envs[@]}" timeout 90 python3 benchmarks/env_throughput.py --batch-sizes 16384 --steps 100 "${sets[@]}" \
    --out "$out/env_$name.json" 2>&1 | grep -E "^ *[0-9]|rror|ailed"
}
e2e() {  # name, then config keys (algo.actor_critics=previous) or environment variables
  local name=$1 sets envs; shift
  echo "== loop: $name"
  assignments --set "$@"
  env "${envs[@]}" timeout 120 python3 benchmarks/train_e2e.py --config $paper --chunks 3 --evals 3 "${sets[@]}" \
    --out "$out/loop_$name.json" 2>&1 | grep -E "^ *[0-9]|compile|evaluation|rror|ailed"
}
upd() {  # name, then config keys or environment variables
  local name=$1 sets envs; shift
  echo "== updates: $name"
  assignments --set "$@"
  env "${envs[@]}" timeout "${UPD_TIMEOUT:-90}" python3 benchmarks/update_throughput.py --config $paper --batch-sizes 512 \
    --updates 1000 "${sets[@]}" --out "$out/updates_$name.json" 2>&1 | grep -E "cmsac|rror|nknown|ailed"
}
if [[ " $groups " == *" env "* ]]; then
  envb default
  envb solver_4_8 solver_iterations=4 ls_iterations=8
  envb solver_2_4_ik1 solver_iterations=2 ls_iterations=4 ik_iterations=1
fi
if [[ " $groups " == *" updates "* ]]; then
  upd default
  upd bf16 algo.matmul_precision=bfloat16
  upd default_again
fi
if [[ " $groups " == *" updates_more "* ]]; then  # measured in sessions 3 and 4: none of these paid
  upd unroll4 train.update_unroll=4
  upd cublas XLA_FLAGS=--xla_gpu_enable_triton_gemm=false
  upd cublaslt XLA_FLAGS=--xla_gpu_enable_cublaslt=true
  # session 3's row: while loops and conds in the graphs, in XLA's own scheduling mode
  upd cmdbuf_while CMSAC_GPU_GRAPHS=off XLA_FLAGS="$while_graphs"
fi
if [[ " $groups " == *" graphs "* ]]; then  # sessions 7-8: CUDA graphs whose independent kernels run at once
  # the default since session 8 (cmsac_jax/gpu_graphs.py); "serial" is XLA's own defaults
  upd default
  upd serial CMSAC_GPU_GRAPHS=off
  upd unrolled XLA_FLAGS=--xla_gpu_command_buffer_unroll_loops=true
  # the actor step against the critics before this update's critic step: the critic and actor
  # steps become independent work that the concurrent graph may overlap (learns worse, session 8)
  upd previous algo.actor_critics=previous
  upd serial_previous algo.actor_critics=previous CMSAC_GPU_GRAPHS=off
  upd default_again
fi
if [[ " $groups " == *" loop "* ]]; then  # session 8: the real chunk and evaluation, and the env step
  e2e default
  e2e serial CMSAC_GPU_GRAPHS=off
  # graphs of while loops and conds in XLA's own scheduling mode (session 8: slower than either)
  e2e cmdbuf_while CMSAC_GPU_GRAPHS=off XLA_FLAGS="$while_graphs"
  envb default
  envb serial CMSAC_GPU_GRAPHS=off
  e2e default_again
fi
if [[ " $groups " == *" tiling "* ]]; then  # compiles for minutes: set UPD_TIMEOUT
  upd tiling_search XLA_FLAGS=--xla_gpu_exhaustive_tiling_search=true
fi
# session 10's four XLA flags that measured 1.01x or more alone
merger=--xla_gpu_dot_merger_threshold_mb=0
multi_output=--xla_gpu_unsupported_enable_triton_multi_output_fusion=true
warps=--xla_gpu_experimental_enable_triton_warp_specialization=true
autotuner=--xla_gpu_experimental_enable_fusion_autotuner=true
if [[ " $groups " == *" flags "* ]]; then  # session 10: XLA's GPU flags one by one, under the default graphs
  upd default
  upd pdl XLA_FLAGS=--xla_gpu_enable_pdl=true
  upd latency_hiding XLA_FLAGS=--xla_gpu_enable_latency_hiding_scheduler=true
  upd no_dot_merger XLA_FLAGS=$merger
  upd triton_multi_output XLA_FLAGS=$multi_output
  upd block_level_rewriter XLA_FLAGS=--xla_gpu_experimental_enable_fusion_block_level_rewriter=true
  upd heroless_fusion XLA_FLAGS=--xla_gpu_experimental_enable_triton_heroless_priority_fusion=true
  upd warp_specialization XLA_FLAGS=$warps
  upd fusion_autotuner XLA_FLAGS=$autotuner
  upd all_triton XLA_FLAGS=--xla_gpu_experimental_all_fusions_with_triton=true
  # the four that measured 1.01 or more alone, together: 1.04x in session 10, where its three
  # rows also had the since-removed algo.actor_input_grad=own (1.02x and 1.00x alone in two
  # calls); not the default
  upd four_together XLA_FLAGS="$merger $multi_output $autotuner $warps"
  upd default_again
fi
if [[ " $groups " == *" flags2 "* ]]; then  # session 42: product flags session 10 did not try
  upd default
  upd cudnn_gemm_fusion XLA_FLAGS=--xla_gpu_cudnn_gemm_fusion_level=2
  upd default_again
fi
merger_on=--xla_gpu_dot_merger_threshold_mb=32  # XLA's own default
if [[ " $groups " == *" bytes "* ]]; then  # sessions 48-49: fewer bytes an update, the same numbers
  upd default  # per_critic_selected, merger off
  upd session48_default XLA_FLAGS=$merger_on algo.critic_inputs=per_critic
  upd per_critic algo.critic_inputs=per_critic
  upd merger_on XLA_FLAGS=$merger_on
  upd default_again
  upd session48_default_again XLA_FLAGS=$merger_on algo.critic_inputs=per_critic
fi
if [[ " $groups " == *" together "* ]]; then  # every lever that made the update faster, at once
  upd default
  upd all_levers XLA_FLAGS="$merger $multi_output $autotuner $warps" algo.matmul_precision=bfloat16 \
    algo.actor_critics=previous
  upd bf16_previous algo.matmul_precision=bfloat16 algo.actor_critics=previous
  upd default_again
fi
if [[ " $groups " == *" kernels "* ]]; then  # session 9: each stacked network pass as one Pallas kernel
  upd default
  upd pallas algo.network_kernel=pallas
  upd pallas_serial algo.network_kernel=pallas CMSAC_GPU_GRAPHS=off
  upd default_again
  e2e default
  e2e pallas algo.network_kernel=pallas
fi
