"""One stacked network pass alone, XLA's kernels against the Pallas kernel of `fused_mlp` at
several kernel shapes: microseconds per pass at the paper config's sizes, in one process.

Passes (batch 512, 256-256 networks of the paper config):
  critic_fwd      the 8 critics (2 agents x 2 phases x twins) on one joint batch, forward
  critic_grad     the same, forward and backward to the parameters (the critic loss)
  actor_fwd       the 2 actors on 552 rows each (next observations and the J_k states)
  actor_critic    each agent's twin critics on its own rows, backward to the input (actor loss)

  python benchmarks/fused_mlp_bench.py --repeats 200 --out runs/bench/fused_mlp.json
"""

from __future__ import annotations

import itertools

import jax
import jax.numpy as jnp

import cli
from common import report, scan_repeats, timed

PASSES = {  # name: (networks, input groups, rows, layer widths, what is differentiated)
    "critic_fwd": (8, 1, 512, (98, 256, 256, 1), None),
    "critic_grad": (8, 1, 512, (98, 256, 256, 1), "params"),
    "actor_fwd": (2, 2, 552, (43, 256, 256, 12), None),
    "actor_critic": (4, 2, 512, (98, 256, 256, 1), "input"),
}


def make_body(fn, wrt):
    def body(carry):
        layers, x = carry
        if wrt is None:
            y = fn(layers, x)
            return layers, x * (1.0 + 1e-9 * jnp.mean(y))
        loss = lambda layers, x: jnp.sum(fn(layers, x) * 0.5)
        if wrt == "params":
            g = jax.grad(loss)(layers, x)
            return jax.tree.map(lambda p, d: p - 1e-9 * d, layers, g), x
        return layers, x - 1e-9 * jax.grad(loss, argnums=1)(layers, x)

    return body


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--repeats", type=cli.positive, default=200, help="passes per timed call (one lax.scan)")
    ap.add_argument("--passes", default=",".join(PASSES), help="comma-separated subset of the passes above")
    ap.add_argument("--tiles", default="0,16,32,64", help="rows per program; 0: fused_mlp's choice")
    ap.add_argument("--chunks", default="32,64,128", help="comma-separated fused_mlp.TUNING['chunk'] values")
    ap.add_argument("--warps", default="4,8", help="comma-separated fused_mlp.TUNING['num_warps'] values")
    ap.add_argument("--full-k", default="0,1", help="fused_mlp.TUNING['full_k'] values")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    from cmsac_jax import fused_mlp

    rows = []
    for name in args.passes.split(","):
        num_stack, groups, batch, sizes, wrt = PASSES[name]
        keys = jax.random.split(jax.random.PRNGKey(0), len(sizes))
        layers = [(jax.random.normal(keys[i], (num_stack, a, b)) / a ** 0.5, jnp.zeros((num_stack, b)))
                  for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:]))]
        x = jax.random.normal(keys[-1], (groups, batch, sizes[0]))
        variants = [("xla", None)]
        grid = (args.full_k, args.tiles, args.chunks, args.warps)
        for full_k, tile, chunk, warps in itertools.product(*(map(int, v.split(",")) for v in grid)):
            variants.append((f"pallas k{'full' if full_k else chunk} t{tile or 'auto'} c{chunk} w{warps}",
                             {"tile": tile or None, "chunk": chunk, "num_warps": warps, "full_k": full_k}))
        base = None
        for label, tuning in variants:
            if tuning is not None:
                fused_mlp.TUNING.update(tuning)
            fn = fused_mlp.plain_mlp if tuning is None else fused_mlp.stacked_mlp
            try:
                first, best, _ = timed(scan_repeats(make_body(fn, wrt), args.repeats), (layers, x))
            except Exception as e:  # a kernel shape Triton cannot compile: report it, go on
                print(f"{name} {label}: failed: {type(e).__name__}: {str(e)[:200]}")
                continue
            us = best / args.repeats * 1e6
            base = us if tuning is None else base
            rows.append({"pass": name, "variant": label, "compile_s": first - best, "us_per_pass": us,
                         "vs_xla": base / us if base else float("nan")})
            print(rows[-1], flush=True)
    report("One stacked network pass: XLA against the Pallas kernel", rows, args.out)


if __name__ == "__main__":
    cli.run(main)
