"""A stack of relu MLPs as one Pallas (Triton) kernel per pass, for the GPU.

XLA runs each layer of the stacked networks as its own GEMM, with the bias, relu and layout
changes between layers as further small kernels: a forward pass of the stacked critics is
four or five kernels in a row, and at batch 512 each of them is too small to fill an H100.
`stacked_mlp` runs the whole forward pass of every network in the stack as ONE kernel: a
program per (network, tile of rows) keeps its tile's activations in registers from the input
to the output. Its backward pass (a `jax.custom_vjp`) is a second kernel of the same shape,
which carries the cotangents from the output back to the input row tile by row tile; the
weight gradients, sums over all rows, are then batched products that XLA runs.

Shapes: S networks, G input groups (network s reads group s // (S // G)), B rows.
- `layers`: [(W (S, d_in, d_out), b (S, d_out)), ...], relu between layers, none after the last.
- `x`: (G, B, d_in); G = 1 when every network reads the same rows (the critics of all agents and
  phases on one joint batch), G = S when each reads its own.
Returns (S, B, d_out).

Triton tiles must have power-of-two sizes: the input and output widths are padded with zeros
(`jnp.pad`, whose gradient slices the padding off again) and the rows to a whole number of
tiles; `supported` says whether the hidden widths allow the kernel. On a CPU the kernels run
in Pallas' interpreter (for tests; slow).
"""

from __future__ import annotations

import functools
import math
import os

import jax
import jax.numpy as jnp
from jax.experimental import pallas as pl

MIN_DIM = 16  # Triton's smallest matmul operand side
# Kernel shape knobs (benchmarks/fused_mlp_bench.py sweeps them): rows per program (None: enough
# programs for the H100's SMs), columns of an activation held as one Triton tensor, and
# Triton's warps and pipeline stages per program.
# CMSAC_PALLAS_TUNING="tile=16,chunk=32,num_warps=8" sets them for a whole process.
# full_k=1: each output chunk is ONE product over the whole input width, the layer's output
# going through global memory (the saved activations) to become the next layer's input.
TUNING = {"tile": None, "chunk": 64, "num_warps": None, "num_stages": None, "full_k": 0}


def parse_tuning(text: str) -> dict:
    """"tile=16,chunk=32" -> {"tile": 16, "chunk": 32}; refuses what the kernels cannot use."""
    out = {}
    for item in filter(None, (t.strip() for t in text.split(","))):
        key, _, value = item.partition("=")
        if key not in TUNING or not value.strip().isdigit():
            raise ValueError(f"CMSAC_PALLAS_TUNING: {item!r} is not KEY=INTEGER with KEY one of {sorted(TUNING)}")
        n = int(value)
        if key in ("tile", "chunk") and (n < MIN_DIM or n & (n - 1)):
            raise ValueError(f"CMSAC_PALLAS_TUNING: {key}={n} must be a power of two of at least {MIN_DIM}")
        out[key] = n
    return out


TUNING.update(parse_tuning(os.environ.get("CMSAC_PALLAS_TUNING", "")))


def _pow2(n: int) -> int:
    return 1 << max(0, math.ceil(math.log2(n)))


def _padded(n: int) -> int:
    return max(MIN_DIM, _pow2(n))


def supported(hidden_sizes) -> bool:
    """The kernel needs power-of-two hidden widths of at least 16."""
    return all(h >= MIN_DIM and h == _pow2(h) for h in hidden_sizes)


def _row_tile(num_programs_per_row: int, rows: int) -> int:
    """Rows per program (16-64): the largest that still gives at least 128 programs, about one
    per SM of an H100 (132)."""
    if TUNING["tile"]:
        return TUNING["tile"]
    tile = 64
    while tile > MIN_DIM and num_programs_per_row * pl.cdiv(rows, tile) < 128:
        tile //= 2
    return tile


def _chunks(width: int) -> tuple[int, int]:
    """(chunk width, number of chunks) of an activation `width` wide."""
    c = min(TUNING["chunk"], width)
    return c, width // c


def _split(ref, width: int):
    c, n = _chunks(width)
    return [ref[:, j * c:(j + 1) * c] for j in range(n)]


def _matmul_chunks(h, w_ref, transpose: bool):
    """h: chunks of (T, d_in) -> chunks of h @ W (or h @ W^T for transpose) as f32."""
    d_in, d_out = w_ref.shape
    if transpose:
        d_in, d_out = d_out, d_in
    ci = d_in // len(h)
    co, n_out = _chunks(d_out)
    out = []
    for m in range(n_out):
        acc = None
        for j, hj in enumerate(h):
            if transpose:  # W is (d_out, d_in) here; take W[m-chunk, j-chunk]^T
                w = w_ref[m * co:(m + 1) * co, j * ci:(j + 1) * ci]
                part = jax.lax.dot_general(hj, w, (((1,), (1,)), ((), ())), preferred_element_type=jnp.float32)
            else:
                w = w_ref[j * ci:(j + 1) * ci, m * co:(m + 1) * co]
                part = jnp.dot(hj, w, preferred_element_type=jnp.float32)
            acc = part if acc is None else acc + part
        out.append(acc)
    return out


def _barrier():
    """Makes this program's global-memory writes visible to all of its threads."""
    if not _interpret():
        from jax.experimental.pallas import triton as pl_triton

        pl_triton.debug_barrier()


def _forward_kernel(*refs, num_layers: int, save: bool):
    x_ref = refs[0]
    w_refs = refs[1:1 + num_layers]
    b_refs = refs[1 + num_layers:1 + 2 * num_layers]
    out_ref = refs[1 + 2 * num_layers]
    hidden_refs = refs[2 + 2 * num_layers:]  # the relu outputs, for the backward pass (save)
    full_k = TUNING["full_k"]
    h = [x_ref[...]] if full_k else _split(x_ref, x_ref.shape[-1])
    for layer in range(num_layers):
        z = _matmul_chunks(h, w_refs[layer], transpose=False)
        co = z[0].shape[-1]
        b = b_refs[layer]
        z = [zm + b[m * co:(m + 1) * co][None, :] for m, zm in enumerate(z)]
        if layer < num_layers - 1:
            z = [jnp.maximum(zm, 0.0) for zm in z]
            for m, zm in enumerate(z if save or full_k else ()):
                hidden_refs[layer][:, m * co:(m + 1) * co] = zm
            if full_k:
                _barrier()
                z = [hidden_refs[layer][...]]
        h = z
    for m, hm in enumerate(h):
        co = hm.shape[-1]
        out_ref[:, m * co:(m + 1) * co] = hm


def _backward_kernel(*refs, num_layers: int):
    """Row-tile chain of the cotangents: g_L = dy; g_{l-1} = (g_l @ W_l^T) * (h_{l-1} > 0).

    Writes the pre-activation cotangent of every layer but the first's input side, and the
    input cotangent (per network)."""
    g_ref = refs[0]
    w_refs = refs[1:1 + num_layers]
    hidden_refs = refs[1 + num_layers:2 * num_layers]
    dx_ref = refs[2 * num_layers]
    dz_refs = refs[2 * num_layers + 1:]  # pre-activation cotangents of layers 0..L-2
    full_k = TUNING["full_k"]
    g = [g_ref[...]] if full_k else _split(g_ref, g_ref.shape[-1])
    for layer in reversed(range(num_layers)):
        back = _matmul_chunks(g, w_refs[layer], transpose=True)  # cotangent of layer's input
        if layer == 0:
            out_ref, mask_ref = dx_ref, None
        else:
            out_ref, mask_ref = dz_refs[layer - 1], hidden_refs[layer - 1]
        cb = back[0].shape[-1]
        if mask_ref is not None:
            back = [jnp.where(mask_ref[:, m * cb:(m + 1) * cb] > 0, bm, 0.0) for m, bm in enumerate(back)]
        for m, bm in enumerate(back):
            out_ref[:, m * cb:(m + 1) * cb] = bm
        if full_k and layer > 0:
            _barrier()
            back = [out_ref[...]]
        g = back


def _rows_spec(tile: int, width: int, per_group: int = 1):
    """Program (s, i) sees rows i*tile.. of group s // per_group (per_group 1: its own rows)."""
    return pl.BlockSpec((pl.squeezed, tile, width), lambda s, i: (s // per_group, i, 0))


def _weight_spec(shape: tuple):
    """Program (s, i) sees all of network s's weight (or bias) of per-network `shape`."""
    return pl.BlockSpec((pl.squeezed,) + shape, lambda s, i: (s,) + (0,) * len(shape))


def _interpret() -> bool:
    return jax.default_backend() == "cpu"


def _call(kernel, name: str, grid, in_specs, out_specs, out_shape):
    """pl.pallas_call with TUNING's warps and stages on a GPU, in the interpreter on a CPU."""
    params = None
    if not _interpret():
        from jax.experimental.pallas import triton as pl_triton

        params = pl_triton.CompilerParams(num_warps=TUNING["num_warps"], num_stages=TUNING["num_stages"])
    return pl.pallas_call(kernel, out_shape=out_shape, grid=grid, in_specs=in_specs, out_specs=out_specs,
                          interpret=_interpret(), compiler_params=params, name=name)


def _forward(ws, bs, x, tile: int, save: bool):
    num_stack, num_layers = ws[0].shape[0], len(ws)
    num_groups, rows, _ = x.shape
    grid = (num_stack, rows // tile)
    hidden = [w.shape[-1] for w in ws[:-1]] if save or TUNING["full_k"] else []
    out_shape = [jax.ShapeDtypeStruct((num_stack, rows, ws[-1].shape[-1]), x.dtype)]
    out_shape += [jax.ShapeDtypeStruct((num_stack, rows, h), x.dtype) for h in hidden]
    outs = _call(
        functools.partial(_forward_kernel, num_layers=num_layers, save=save), "stacked_mlp_forward", grid,
        in_specs=[_rows_spec(tile, x.shape[-1], num_stack // num_groups)]
        + [_weight_spec(p.shape[1:]) for p in ws + bs],
        out_specs=[_rows_spec(tile, d) for d in [ws[-1].shape[-1], *hidden]],
        out_shape=out_shape,
    )(x, *ws, *bs)
    return outs[0], outs[1:]


def _backward(ws, hiddens, g, tile: int):
    num_stack, num_layers = ws[0].shape[0], len(ws)
    rows = g.shape[1]
    d_in = ws[0].shape[1]
    out_shape = [jax.ShapeDtypeStruct((num_stack, rows, d_in), g.dtype)]
    out_shape += [jax.ShapeDtypeStruct(h.shape, g.dtype) for h in hiddens]
    outs = _call(
        functools.partial(_backward_kernel, num_layers=num_layers), "stacked_mlp_backward", (num_stack, rows // tile),
        in_specs=[_rows_spec(tile, g.shape[-1])] + [_weight_spec(w.shape[1:]) for w in ws]
        + [_rows_spec(tile, h.shape[-1]) for h in hiddens],
        out_specs=[_rows_spec(tile, d) for d in [d_in, *(h.shape[-1] for h in hiddens)]],
        out_shape=out_shape,
    )(g, *ws, *hiddens)
    return outs[0], outs[1:]


@functools.partial(jax.custom_vjp, nondiff_argnums=(3,))
def _stacked(ws, bs, x, tile):
    return _forward(ws, bs, x, tile, save=False)[0]


def _stacked_fwd(ws, bs, x, tile):
    y, hiddens = _forward(ws, bs, x, tile, save=True)
    return y, (ws, hiddens, x)


def _stacked_bwd(tile, res, g):
    ws, hiddens, x = res
    num_stack = ws[0].shape[0]
    num_groups = x.shape[0]
    dx_stack, dzs = _backward(ws, hiddens, g, tile)
    # pre-activation cotangent of each layer, and that layer's input
    cotangents = list(dzs) + [g]
    inputs = [None] + list(hiddens)
    dws, dbs = [], []
    for layer, dz in enumerate(cotangents):
        if layer == 0:
            xs = x.reshape(num_groups, 1, *x.shape[1:])
            dz_g = dz.reshape(num_groups, num_stack // num_groups, *dz.shape[1:])
            dw = jnp.einsum("gubi,gsbo->gsio", xs, dz_g).reshape(num_stack, *ws[0].shape[1:])
        else:
            dw = jnp.einsum("sbi,sbo->sio", inputs[layer], dz)
        dws.append(dw)
        dbs.append(jnp.sum(dz, axis=1))
    dx = jnp.sum(dx_stack.reshape(num_groups, num_stack // num_groups, *dx_stack.shape[1:]), axis=1)
    return dws, dbs, dx


_stacked.defvjp(_stacked_fwd, _stacked_bwd)


def stacked_mlp(layers, x: jax.Array) -> jax.Array:
    """Every network of the stack on its group's rows; see the module docstring for shapes."""
    ws = [w for w, _ in layers]
    bs = [b for _, b in layers]
    if not supported([w.shape[-1] for w in ws[:-1]]):
        raise ValueError(f"stacked_mlp: hidden widths {[w.shape[-1] for w in ws[:-1]]} must be powers of two >= "
                         f"{MIN_DIM} (Triton's tile sizes)")
    num_stack = ws[0].shape[0]
    num_groups, rows, d_in = x.shape
    if num_stack % num_groups:
        raise ValueError(f"stacked_mlp: {num_stack} networks cannot share {num_groups} input groups evenly")
    d_in_pad, d_out = _padded(d_in), ws[-1].shape[-1]
    d_out_pad = _padded(d_out)
    tile = _row_tile(num_stack, rows)
    rows_pad = pl.cdiv(rows, tile) * tile
    x = jnp.pad(x, ((0, 0), (0, rows_pad - rows), (0, d_in_pad - d_in)))
    ws = [jnp.pad(ws[0], ((0, 0), (0, d_in_pad - d_in), (0, 0)))] + ws[1:]
    ws[-1] = jnp.pad(ws[-1], ((0, 0), (0, 0), (0, d_out_pad - d_out)))
    bs = bs[:-1] + [jnp.pad(bs[-1], ((0, 0), (0, d_out_pad - d_out)))]
    y = _stacked(ws, bs, x, tile)
    return y[:, :rows, :d_out]


def plain_mlp(layers, x: jax.Array, precision=None) -> jax.Array:
    """What `stacked_mlp` computes, as plain products, bias and relu that XLA compiles (the
    reference of the tests and the benchmark's XLA side)."""
    h = jnp.repeat(x, layers[0][0].shape[0] // x.shape[0], axis=0)
    for i, (w, b) in enumerate(layers):
        h = jnp.einsum("sbi,sio->sbo", h, w, precision=precision) + b[:, None]
        if i < len(layers) - 1:
            h = jax.nn.relu(h)
    return h


def dense_layers(params, stack_ndim: int):
    """flax `MLP` params with `stack_ndim` leading stack axes -> [(W (S, i, o), b (S, o)), ...]."""
    tree = params["params"]
    names = sorted(tree, key=lambda n: int(n.split("_")[-1]))
    out = []
    for name in names:
        w, b = tree[name]["kernel"], tree[name]["bias"]
        s = math.prod(w.shape[:stack_ndim])
        out.append((w.reshape(s, *w.shape[stack_ndim:]), b.reshape(s, *b.shape[stack_ndim:])))
    return out
