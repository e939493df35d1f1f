# session 28: the actor loss's min over the twin critics as an elementwise minimum of the two
# (jnp.minimum(q[:, :, 0], q[:, :, 1])) instead of a reduction (jnp.min(q, axis=2)): the same values,
# and the same gradients at ties too (both split the cotangent in halves). Compiled for an H100 on
# this CPU as in flat_adam.sh, HEAD's counts first (needs jax-cuda12-plugin in /tmp/cudaplug).
set -e
rm -rf /tmp/twin && mkdir /tmp/twin && git archive HEAD | tar -x -C /tmp/twin
python3 - <<'PY'
p = "/tmp/twin/cmsac_jax/losses.py"; s = open(p).read()
old = "jnp.where(chosen, jnp.min(q_all, axis=2), 0.0)"
assert old in s
open(p, "w").write(s.replace(old, "jnp.where(chosen, jnp.minimum(q_all[:, :, 0], q_all[:, :, 1]), 0.0)"))
PY
for m in merger nomerger; do
  [[ $m == nomerger ]] && export XLA_FLAGS=--xla_gpu_dot_merger_threshold_mb=0 || export XLA_FLAGS=
  for code in head twin; do
    dir=$PWD; [[ $code == twin ]] && dir=/tmp/twin
    (cd $dir && PYTHONPATH=/tmp/cudaplug:$dir python3 benchmarks/program_size.py --gpu-target benchmarks/h100_target.txtpb \
      --variant ${code}_$m 2>&1 | grep -E "^ +${code}_$m")
  done
done
# the gradients at a tie and off one, for both forms (the same: 0.5 / 0.5 at a tie)
python3 -c "
import jax, jax.numpy as jnp
q = jnp.array([[1.0, 1.0], [2.0, 3.0]])
print('reduction  ', jax.grad(lambda q: jnp.sum(jnp.min(q, axis=1)))(q).tolist())
print('elementwise', jax.grad(lambda q: jnp.sum(jnp.minimum(q[:, 0], q[:, 1])))(q).tolist())
" 2>&1 | grep -E "^(reduction|elementwise)"
