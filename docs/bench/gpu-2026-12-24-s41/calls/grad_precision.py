"""Session 41: are the Pallas kernels' gradients wrong, or is the 2% tolerance of
tests/test_fused_mlp.py too tight for TF32 on a GPU? For the test's shapes and loss, the largest
error relative to the largest magnitude (the test's `close`) of the values and of each gradient
leaf against plain float32 layers at precision="highest", for: the Pallas kernels, and XLA's own
plain layers at its default precision and at "high". If XLA's default is as far off as the
kernels, it is the tolerance.  Run: python3 grad_precision.py [OUT.json]"""

import json
import sys

import jax
import jax.numpy as jnp
import numpy as np

from cmsac_jax import fused_mlp

SHAPES = [(8, 1, 40, (98, 256, 256, 1)), (4, 2, 70, (98, 64, 32, 1)), (2, 2, 100, (43, 256, 256, 12))]


def random_layers(key, num_stack, sizes):
    keys = jax.random.split(key, 2 * len(sizes))
    return [(jax.random.normal(keys[2 * i], (num_stack, d_in, d_out)) / np.sqrt(d_in),
             0.1 * jax.random.normal(keys[2 * i + 1], (num_stack, d_out)))
            for i, (d_in, d_out) in enumerate(zip(sizes[:-1], sizes[1:]))]


def close(a, b):
    return float(jnp.max(jnp.abs(a - b)) / (jnp.max(jnp.abs(b)) + 1e-12))


def main():
    fns = {"pallas": fused_mlp.stacked_mlp,
           "xla_default": lambda l, x: fused_mlp.plain_mlp(l, x),
           "xla_high": lambda l, x: fused_mlp.plain_mlp(l, x, precision="high")}
    ref = lambda l, x: fused_mlp.plain_mlp(l, x, precision="highest")
    loss = lambda fn: jax.jit(jax.grad(lambda l, x: jnp.sum(jnp.sin(fn(l, x))), argnums=(0, 1)))
    rows = []
    print(f"backend {jax.default_backend()}, {jax.devices()[0].device_kind}")
    print(f"{'shape':34s} {'kernel':12s} {'values':>8s} {'grad max':>9s} {'grad per leaf'}")
    for stack, groups, n, sizes in SHAPES:
        layers = random_layers(jax.random.PRNGKey(0), stack, sizes)
        x = jax.random.normal(jax.random.PRNGKey(1), (groups, n, sizes[0]))
        want_y, want_g = ref(layers, x), jax.tree.leaves(loss(ref)(layers, x))
        for name, fn in fns.items():
            y = jax.jit(fn)(layers, x)
            g = jax.tree.leaves(loss(fn)(layers, x))
            errs = [close(a, b) for a, b in zip(g, want_g)]
            row = dict(shape=[stack, groups, n, list(sizes)], kernel=name, values=close(y, want_y),
                       grads=errs, grad_max=max(errs))
            rows.append(row)
            print(f"{str((stack, groups, n, sizes)):34s} {name:12s} {row['values']:8.1e} {row['grad_max']:9.1e} "
                  + " ".join(f"{e:.1e}" for e in errs), flush=True)
    if len(sys.argv) > 1:
        with open(sys.argv[1], "w") as f:
            json.dump(dict(backend=jax.default_backend(), device=jax.devices()[0].device_kind, rows=rows), f, indent=1)


if __name__ == "__main__":
    main()
