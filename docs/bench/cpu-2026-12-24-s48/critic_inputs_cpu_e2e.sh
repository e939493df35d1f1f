# The training loop as `python train.py` runs it on this CPU (configs/default.yaml: 32 copies, 64-64 networks, batch
# 128, 2 updates an iteration), with algo.critic_inputs per_critic (the default) and shared, interleaved, each row
# its own process: train_e2e.py's env steps/s over two chunks after the compiling one, and the first two rows of
# update_throughput.py at the config's batch of 128 and the same forms.
# bash docs/bench/cpu-2026-12-24-s48/critic_inputs_cpu_e2e.sh > docs/bench/cpu-2026-12-24-s48/critic_inputs_cpu_e2e.txt
for form in per_critic shared per_critic shared; do
  echo "== algo.critic_inputs=$form"
  python3 benchmarks/update_throughput.py --config configs/default.yaml --batch-sizes 128 --updates 400 \
    --set algo.critic_inputs=$form 2>&1 | grep -v warp | tail -1
  python3 benchmarks/train_e2e.py --config configs/default.yaml --chunks 2 --set algo.critic_inputs=$form 2>&1 \
    | grep -v warp | tail -2
done
