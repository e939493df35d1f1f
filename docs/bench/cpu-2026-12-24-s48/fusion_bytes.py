"""Bytes each kernel of the update scan's loop body moves, from an optimized HLO (program_size.py --hlo-dir).

For every fusion and custom call in the update scan's body (program_size.py's `update_body`), the bytes
of its output and of its operands, and what its metadata names it after; printed largest first, with the sums
for products (gemm fusions and cuBLAS calls) and for the rest. Operand bytes count whole operands, so a kernel
that reads a slice of one (a gather, a dynamic slice) is overstated. No timing of its own: `--profile` sets
beside each kernel the microseconds a kernel of the same name took in a kernel_profile.py JSON (a GPU's, whose
program is kernel_profile's and not this one, so a name's match is a guess that the sizes say whether to trust),
and the bandwidth that implies.

  python docs/bench/cpu-2026-12-24-s48/fusion_bytes.py /tmp/hlo48/r16/default.hlo.txt.gz [--top 40] \
      [--profile docs/bench/gpu-2026-12-24-s48/call4/kernels_off_runs16.json]
"""

import argparse
import gzip
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "benchmarks"))
from program_size import _computations, update_body  # noqa: E402

SIZES = {"f32": 4, "s32": 4, "u32": 4, "pred": 1, "bf16": 2, "f16": 2, "s8": 1, "u8": 1, "f64": 8, "s64": 8,
         "u64": 8}
SHAPE = re.compile(r"\b(f32|s32|u32|pred|bf16|f16|s8|u8|f64|s64|u64)\[([0-9,]*)\]")
INSTR = re.compile(r"^\s*(?:ROOT )?%([\w.\-]+) = (.*?) (fusion|custom-call|[\w\-]+)\((.*?)\)(?:, |$)")


def nbytes(shape_text):
    total = 0
    for dtype, dims in SHAPE.findall(shape_text):
        n = 1
        for d in filter(None, dims.split(",")):
            n *= int(d)
        total += n * SIZES[dtype]
    return total


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("hlo")
    p.add_argument("--top", type=int, default=40)
    p.add_argument("--profile", default=None, help="a kernel_profile.py JSON whose kernels' times to set beside")
    a = p.parse_args()
    timed = {}
    if a.profile:
        import json

        with open(a.profile) as f:
            timed = {r["op"]: r["us"] for r in json.load(f)["all_ops"]}
    with (gzip.open if a.hlo.endswith(".gz") else open)(a.hlo, "rt") as f:
        comps = _computations(f.read())
    body = update_body(comps)  # the update scan's loop body, as program_size.py counts it
    shapes = {m.group(1): m.group(2) for lines in comps.values() for line in lines if (m := INSTR.match(line))}
    rows = []
    for line in comps[body]:
        m = INSTR.match(line)
        if not m or m.group(3) not in ("fusion", "custom-call"):
            continue
        name, shape, _, args = m.groups()
        meta = re.search(r'op_name="([^"]*)"', line)
        where = meta.group(1).split("closed_call/")[-1] if meta else ""
        out = nbytes(shape)
        inp = sum(nbytes(shapes.get(o, "")) for o in re.findall(r"%([\w.\-]+)", args))
        rows.append((out + inp, out, inp, name, "__cublas" in line or "gemm" in name, where))
    rows.sort(reverse=True)
    print(f"{body}: {len(rows)} kernels")
    print(f"{'MB moved':>9} {'out MB':>8} {'in MB':>8} {'us':>7} {'TB/s':>5}  kernel  (named after)")
    for tot, out, inp, name, gemm, where in rows[:a.top]:
        us = timed.get(name.replace(".", "_"))
        t = f"{us:7.1f} {tot / us / 1e6:5.2f}" if us else f"{'':7} {'':5}"
        print(f"{tot / 1e6:9.1f} {out / 1e6:8.1f} {inp / 1e6:8.1f} {t}  {name}{' [product]' if gemm else ''}  ({where[:70]})")
    g = sum(r[0] for r in rows if r[4])
    o = sum(r[0] for r in rows if not r[4])
    print(f"products: {g / 1e6:.1f} MB; other kernels: {o / 1e6:.1f} MB; all: {(g + o) / 1e6:.1f} MB per loop body")


if __name__ == "__main__":
    main()
