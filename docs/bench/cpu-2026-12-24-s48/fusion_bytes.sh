# The bytes each kernel of the update scan's body moves, for 16 runs vmapped and 1 run, with the critics' passes
# written three ways (algo.critic_inputs per_critic, the default, shared and per_critic_selected; the same numbers
# up to float rounding) and XLA's dot merger on (the default) and off, compiled on this CPU for an H100 it does not have
# (program_size.py --gpu-target; needs jax's CUDA plugin:
#   pip install --target /tmp/cudaplug --no-deps jax-cuda12-plugin==0.10.2 jax-cuda12-pjrt==0.10.2).
# At the defaults each kernel is set beside the H100's kernel of the same name (session 48's call 4, XLA's
# defaults: the concurrent graphs hide the kernels from the profiler), where one has it.
# bash docs/bench/cpu-2026-12-24-s48/fusion_bytes.sh > docs/bench/cpu-2026-12-24-s48/fusion_bytes.txt
d=$(mktemp -d)
for r in 16 1; do
  for c in per_critic shared per_critic_selected; do
    for m in merger nomerger; do
      flags=""; [ $m = nomerger ] && flags=--xla_gpu_dot_merger_threshold_mb=0
      echo "== runs $r, algo.critic_inputs=$c, $m (XLA_FLAGS=$flags)"
      XLA_FLAGS="$flags" PYTHONPATH=/tmp/cudaplug python3 benchmarks/program_size.py \
        --config configs/paper_ellipse_cmsac.yaml --set algo.critic_inputs=$c \
        --gpu-target benchmarks/h100_target.txtpb --runs $r --hlo-dir $d/r$r$c$m 2>&1 | grep -v warp | tail -2
      prof=""; top=${TOP:-30}
      if [ $c$m = per_criticmerger ]; then prof="--profile docs/bench/gpu-2026-12-24-s48/call4/kernels_off_runs$r.json"
      else top=${TOP_OTHERS:-8}; fi
      python3 docs/bench/cpu-2026-12-24-s48/fusion_bytes.py $d/r$r$c$m/default.hlo.txt.gz --top $top $prof
    done
  done
done
rm -rf $d
