"""Session 16, this CPU, no GPU: does XLA fuse a layer's bias add into its product when the bias
was updated earlier in the same loop body? A small stand-in for one update (8 stacked 60-256-256-1
relu MLPs, batch 512, compiled for an H100 through the CUDA plugin, no autotuning): a gradient step
on the MLPs, then a gradient to their input through the updated MLPs (what the actor loss does
through the updated critics). Prints the loop body's kernels, its longest kernel chain and the
chain's kernels (benchmarks/program_size.py's count). It compiles with the dot merger off, as the
real update's 30-kernel chain does: with it on, XLA joined the two passes' products into one
where the second pass used the weights from before the step (seen in trial runs, not printed here).

  fresh: the second pass on the updated weights and biases (the real update's case);
  stale_bias: the same with the biases from before the step (a different algorithm: only to
              show what keeps the bias add out of the product);
  fresh_barrier: fresh, the updated params passed through jax.lax.optimization_barrier first.

  PYTHONPATH=/tmp/cudaplug:$PWD python docs/bench/cpu-2026-12-18-s16/fresh_bias_micro.py fresh stale_bias fresh_barrier
"""

import os
import re
import sys

os.environ["XLA_FLAGS"] = os.environ.get("XLA_FLAGS", "") + " --xla_gpu_dot_merger_threshold_mb=0"
sys.path.insert(0, os.path.join(os.getcwd(), "benchmarks"))

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import program_size as ps  # noqa: E402

STACK, ROWS, IN, HIDDEN = 8, 512, 60, 256


def mlp(params, x):
    for i, (w, b) in enumerate(params):
        x = jnp.einsum("sbi,sio->sbo", x, w) + b[:, None, :]
        if i < len(params) - 1:
            x = jax.nn.relu(x)
    return x


def program(mode):
    def body(carry, xs):
        params, a = carry
        x, x2 = xs
        grads = jax.grad(lambda p: jnp.mean(mlp(p, x) ** 2))(params)
        new = jax.tree.map(lambda p, g: p - 1e-3 * g, params, grads)
        second = {"fresh": new, "stale_bias": [(w, b) for (w, _), (_, b) in zip(new, params)],
                  "fresh_barrier": jax.lax.optimization_barrier(new)}[mode]
        grad_a = jax.grad(lambda a: jnp.mean(mlp(second, x2 + a)))(a)
        return (new, a - grad_a), None

    return lambda carry, xs: jax.lax.scan(body, carry, xs)[0]


def main():
    dev = ps._gpu_target_device("benchmarks/h100_target.txtpb")
    params = [(jnp.zeros((STACK, i, o)), jnp.zeros((STACK, o))) for i, o in [(IN, HIDDEN), (HIDDEN, HIDDEN), (HIDDEN, 1)]]
    carry = (params, jnp.zeros((STACK, ROWS, IN)))
    xs = (jnp.zeros((4, STACK, ROWS, IN)), jnp.zeros((4, STACK, ROWS, IN)))
    on_dev = lambda a: jax.ShapeDtypeStruct(a.shape, a.dtype, sharding=jax.sharding.SingleDeviceSharding(dev))
    for mode in sys.argv[1:]:
        if mode not in ("fresh", "stale_bias", "fresh_barrier"):
            raise SystemExit(f"unknown mode {mode!r}: use fresh, stale_bias and/or fresh_barrier")
        hlo = jax.jit(program(mode)).trace(*jax.tree.map(on_dev, (carry, xs))).lower().compile().as_text()
        r = ps.count_ops(hlo)
        print(f"{mode}: {r['scan_kernels']} kernels in the loop body, longest chain {r['scan_depth']}")
        for name in r["scan_chain"]:
            shape = re.search(r"^\s*(?:ROOT )?%" + re.escape(name) + r" = (\S+) ", hlo, re.M).group(1)
            print(f"    {name:30s} {shape}")


if __name__ == "__main__":
    main()
