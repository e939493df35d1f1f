# session 28: Adam over one flat vector per network stack (optax.flatten around scale_by_adam), the
# "one flat parameter vector" lever of docs/performance.md, as XLA compiles the update for an H100 on
# this CPU (no GPU; needs jax-cuda12-plugin==0.10.2 in /tmp/cudaplug, README). The code at HEAD and a
# copy of it in /tmp/flat with the one-line change, dot merger on (XLA's default) and off.
set -e; d=docs/bench/cpu-2026-12-21-s28
rm -rf /tmp/flat && mkdir /tmp/flat && git archive HEAD | tar -x -C /tmp/flat
sed -i 's/    adam = optax.scale_by_adam()/    adam = optax.flatten(optax.scale_by_adam())/' /tmp/flat/cmsac_jax/training.py
grep -q "optax.flatten" /tmp/flat/cmsac_jax/training.py
for m in merger nomerger; do
  [[ $m == nomerger ]] && export XLA_FLAGS=--xla_gpu_dot_merger_threshold_mb=0 || export XLA_FLAGS=
  for code in head flat; do
    dir=$PWD; [[ $code == flat ]] && dir=/tmp/flat
    (cd $dir && PYTHONPATH=/tmp/cudaplug:$dir python3 benchmarks/program_size.py --gpu-target benchmarks/h100_target.txtpb \
      --variant ${code}_$m --hlo-dir /tmp/hlo_flat_$m 2>&1 | grep -E "^ +${code}_$m")
  done
done
# the two chains at XLA's defaults, head first (flat_adam_chains.txt)
for v in head flat; do python3 benchmarks/program_size.py --from-hlo /tmp/hlo_flat_merger/${v}_merger.hlo.txt.gz 2>&1 \
  | sed -n '/longest/,/^$/p'; done > $d/flat_adam_chains.txt
