# session 13: does slicing each update's next observations one update ahead (next_obs_ahead.patch: the update scan
# carries them) shorten the update's kernel chain, as XLA compiles it for an H100 on this CPU (no GPU)? The code at
# 631d244 against it with the patch applied, in /tmp/chain_{before,now}; then, with the patch, one iteration's
# updates (G = 4, smoke config) from one saved state against 631d244's, bit for bit (session 12's equal_update.py).
# Needs jax-cuda12-plugin==0.10.2 in /tmp/cudaplug (pip install --target /tmp/cudaplug jax-cuda12-plugin==0.10.2
# jax-cuda12-pjrt==0.10.2).
d=$PWD/docs/bench/gpu-2026-12-15-s13/deviceless; u=$PWD/docs/bench/gpu-2026-12-15-s12/equal/equal_update.py
for code in before now; do
  rm -rf /tmp/chain_$code; mkdir -p /tmp/chain_$code; git archive 631d244 | tar -x -C /tmp/chain_$code
done
(cd /tmp/chain_now && patch -s -p1 < $d/next_obs_ahead.patch)
for m in merger nomerger; do
  [[ $m == nomerger ]] && export XLA_FLAGS=--xla_gpu_dot_merger_threshold_mb=0 || export XLA_FLAGS=
  for code in before now; do
    (cd /tmp/chain_$code && PYTHONPATH=/tmp/cudaplug:$PWD python benchmarks/program_size.py --gpu-target \
      benchmarks/h100_target.txtpb --variant ${code}:algo.critic_inputs=per_critic \
      --variant ${code}_previous:algo.actor_critics=previous --hlo-dir /tmp/hlo_${code}_$m) 2>&1 | grep -E "^ *$code" | sed "s/^/$m /"
  done
  python benchmarks/program_size.py --from-hlo /tmp/hlo_now_$m/now.hlo.txt.gz 2>&1 | grep -A 40 "longest" | grep -E "longest|^  " > $d/chain_now_$m.txt
done
unset XLA_FLAGS; rm -f /tmp/state.pkl
for code in before now; do python $u /tmp/chain_$code /tmp/eq_$code.npz 2>&1 | grep -v warp; done
python -c "
import numpy as np
a, b = np.load('/tmp/eq_before.npz'), np.load('/tmp/eq_now.npz')
print(sum(np.array_equal(a[k], b[k]) for k in a.files), 'of', len(a.files), 'leaves bit for bit equal')"
