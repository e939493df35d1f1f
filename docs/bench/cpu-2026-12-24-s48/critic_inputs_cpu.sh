# The three forms of algo.critic_inputs on this CPU: update_throughput.py for the default config (its 64-64
# networks; the table's last row, batch 512, is kept, not the config's 128) and the paper config at batch 512, each row its own process, interleaved, the default form first and
# last. bash docs/bench/cpu-2026-12-24-s48/critic_inputs_cpu.sh > docs/bench/cpu-2026-12-24-s48/critic_inputs_cpu.txt
for cfg in "configs/default.yaml --updates 200" "configs/paper_ellipse_cmsac.yaml --batch-sizes 512 --updates 40"; do
  for form in per_critic per_critic_selected shared per_critic per_critic_selected; do
    echo "== $cfg, algo.critic_inputs=$form"
    python3 benchmarks/update_throughput.py --config $cfg --set algo.critic_inputs=$form 2>&1 | grep -v warp | tail -1
  done
done
