# session 13: two changes that keep the algorithm, tried on copies of 631d244 (not landed), against it, in the
# update's kernel chain as XLA compiles it for an H100 on this CPU (no GPU):
#   now:   next_obs_ahead.patch, each update's next observations sliced one update ahead (the scan carries them);
#   split: split_first_layer.patch, algo.critic_inputs=split, the critics' first layer as obs @ W_obs + act @ W_act.
# Then, with next_obs_ahead.patch, one iteration's updates (G = 4, smoke config) from one saved state against
# 631d244's, bit for bit (session 12's equal_update.py). Needs jax-cuda12-plugin==0.10.2 in /tmp/cudaplug
# (pip install --target /tmp/cudaplug jax-cuda12-plugin==0.10.2 jax-cuda12-pjrt==0.10.2).
d=$PWD/docs/bench/gpu-2026-12-15-s13/deviceless; u=$PWD/docs/bench/gpu-2026-12-15-s12/equal/equal_update.py
for code in before now split; do
  rm -rf /tmp/chain_$code; mkdir -p /tmp/chain_$code; git archive 631d244 | tar -x -C /tmp/chain_$code
done
(cd /tmp/chain_now && patch -s -p1 < $d/next_obs_ahead.patch)
(cd /tmp/chain_split && patch -s -p1 < $d/split_first_layer.patch)
for m in merger nomerger; do
  [[ $m == nomerger ]] && export XLA_FLAGS=--xla_gpu_dot_merger_threshold_mb=0 || export XLA_FLAGS=
  for code in before now split; do
    form=per_critic; [[ $code == split ]] && form=split
    (cd /tmp/chain_$code && PYTHONPATH=/tmp/cudaplug:$PWD python benchmarks/program_size.py --gpu-target \
      benchmarks/h100_target.txtpb --variant ${code}:algo.critic_inputs=$form \
      --variant ${code}_previous:algo.critic_inputs=$form,algo.actor_critics=previous --hlo-dir /tmp/hlo_${code}_$m) 2>&1 \
      | grep -E "^ *$code" | sed "s/^/$m /"
  done
  python benchmarks/program_size.py --from-hlo /tmp/hlo_now_$m/now.hlo.txt.gz 2>&1 | grep -A 40 "longest" | grep -E "longest|^  " > $d/chain_now_$m.txt
done
unset XLA_FLAGS; rm -f /tmp/state.pkl
for code in before now; do python $u /tmp/chain_$code /tmp/eq_$code.npz 2>&1 | grep -v warp; done
python -c "
import numpy as np
a, b = np.load('/tmp/eq_before.npz'), np.load('/tmp/eq_now.npz')
print(sum(np.array_equal(a[k], b[k]) for k in a.files), 'of', len(a.files), 'leaves bit for bit equal')"
