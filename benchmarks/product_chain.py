r"""What one matrix product of the update's shape costs on this device, at each matmul precision.

The update's longest chain of dependent kernels is mostly products of the critics' shape: the
stacked critics (2 agents x 2 phases x twins = 8) times the batch's rows, through a
width x width layer. This times `--length` such products in a row, relu(h @ W + b) each, repeated
`--repeats` times in one `lax.scan` (update_parts.py's chain row), for every combination of:

  --precisions  jax's default matmul precision while the chain is traced: default (XLA's own
                choice for float32), tensorfloat32, highest (float32 throughout), bfloat16
                (BF16_BF16_F32: bfloat16 operands, float32 accumulation, algo.matmul_precision's)
  --layouts     stacked: one batched product over the stacks, as the update has them; flat: the
                stacks' rows as one (stacks x rows) x width product through one weight, the same
                arithmetic with no batch dimension (a floor to compare with, not the update's math)
  --rows        rows per stack (the batch size)

`--gemm-config BMxBNxBK/STAGES/WARPS` forces the Triton tiling of every product of every row
(xla_gpu_override_gemm_autotuner, on these programs alone; no effect on a CPU); `auto` (the
default) leaves it to XLA's autotuner. One tiling per process: XLA keeps its autotuning results in
memory for the process, so a second tiling of the same products would get the first one's.

Each row gives us per product and the arithmetic rate (2 x stacks x rows x width^2 per product, in
TFLOP/s), the tilings the compiled program has (`tiles`, from its HLO: what a forced tiling really
gave), and vs_base, its time over the first row at the same rows and layout. Each row is also
printed as it is measured, so that a call cut short keeps the rows it measured.
`--hlo-dir DIR` writes each variant's optimized HLO there, which names the kernel XLA chose for
the products (a Triton fusion and its tiling, or a cuBLAS call) and the precision it ran at.

  python benchmarks/product_chain.py --rows 128,512 --out runs/bench/product_chain.json
"""

from __future__ import annotations

import os

import jax
import jax.numpy as jnp

import cli
from common import compiled, gemm_tiles, report, timed

PRECISIONS = {"default": None, "tensorfloat32": "tensorfloat32", "highest": "highest", "bfloat16": "BF16_BF16_F32"}
LAYOUTS = ("stacked", "flat")


def chain(stacks: int, rows: int, width: int, length: int, repeats: int, layout: str = "stacked"):
    """(function, its arguments): `repeats` x `length` dependent relu(h @ W + b) products (also
    update_parts.py's chain row, stacked)."""
    keys = jax.random.split(jax.random.PRNGKey(3), 3)
    w = jax.random.normal(keys[0], (length, stacks, width, width)) / jnp.sqrt(width)
    b = 0.01 * jax.random.normal(keys[1], (length, stacks, 1, width))
    h = jax.random.normal(keys[2], (stacks, rows, width))
    if layout == "flat":  # one weight for all the stacks' rows: the same arithmetic, no batch dimension
        w, b, h = w[:, 0], b[:, 0], h.reshape(stacks * rows, width)
    product = (lambda h, w: jnp.einsum("sbi,sio->sbo", h, w)) if layout == "stacked" else jnp.matmul

    def body(h, _):
        for i in range(length):
            h = jax.nn.relu(product(h, w[i]) + b[i])
        return h / (1.0 + jnp.max(jnp.abs(h))), None  # bounded over the repetitions

    return jax.jit(lambda h, w, b: jax.lax.scan(body, h, None, length=repeats)[0]), (h, w, b)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--rows", type=cli.counts, default="512", help="comma-separated rows per stack (the batch size)")
    ap.add_argument("--stacks", type=cli.positive, default=8, help="stacked networks (the update's critics: 8)")
    ap.add_argument("--width", type=cli.positive, default=256, help="the layer's width (the paper's hidden size)")
    ap.add_argument("--length", type=cli.positive, default=16, help="dependent products per repetition")
    ap.add_argument("--repeats", type=cli.positive, default=1000, help="repetitions per timed call (one lax.scan)")
    ap.add_argument("--precisions", type=cli.choices(tuple(PRECISIONS)), default=",".join(PRECISIONS),
                    help=f"comma-separated, of {','.join(PRECISIONS)}")
    ap.add_argument("--layouts", type=cli.choices(LAYOUTS), default=",".join(LAYOUTS),
                    help=f"comma-separated, of {','.join(LAYOUTS)}")
    ap.add_argument("--gemm-config", type=cli.gemm_config, default="auto",
                    help=f"the Triton tiling of every product: auto (XLA's autotuner) or {cli.GEMM_FORM}")
    ap.add_argument("--hlo-dir", default=None, help="write each variant's optimized HLO here")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    rows, base = [], {}
    tiling = "auto" if args.gemm_config is None else cli.gemm_text(args.gemm_config)
    for n, layout, name in [(n, layout, name) for n in args.rows for layout in args.layouts for name in args.precisions]:
        fn, fn_args = chain(args.stacks, n, args.width, args.length, args.repeats, layout)
        row = {"rows": n, "layout": layout, "precision": name, "gemm": tiling}
        try:
            with jax.default_matmul_precision(PRECISIONS[name]):
                program = compiled(fn, fn_args, args.gemm_config)
        except Exception as e:  # XLA's CPU backend refuses the bfloat16 preset for some shapes
            rows.append({**row, "error": f"{type(e).__name__}: {str(e).splitlines()[0][:80]}"})
            print(rows[-1], flush=True)
            continue
        hlo = program.as_text()
        if args.hlo_dir:
            os.makedirs(args.hlo_dir, exist_ok=True)
            with open(os.path.join(args.hlo_dir, f"chain_{layout}_{n}_{name}_{tiling.replace('/', '-')}.txt"), "w") as f:
                f.write(hlo)
        first, best, _ = timed(program, *fn_args)
        us = 1e6 * best / (args.repeats * args.length)
        ref = base.setdefault((n, layout), us)
        rows.append({**row, "tiles": gemm_tiles(hlo), "us_per_product": us,
                     "tflop_per_s": 2 * args.stacks * n * args.width ** 2 / us / 1e6, "vs_base": us / ref})
        print(rows[-1], flush=True)
    report(f"Chains of dependent products, {args.stacks} stacks x rows x {args.width} through {args.width} x "
           f"{args.width}, relu(h @ W + b) each", rows, args.out)


if __name__ == "__main__":
    cli.run(main)
