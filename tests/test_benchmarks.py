"""The benchmark scripts' own logic that needs no timing: the kernel chain counted in HLO text."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "benchmarks"))
import program_size  # noqa: E402

BODY = """\
  %p = (s32[], f32[4]{0}) parameter(0)
  %i = s32[] get-tuple-element(%p), index=0
  %x = f32[4]{0} get-tuple-element(%p), index=1
  %a = f32[4]{0} fusion(%x), kind=kLoop, calls=%fa, metadata={op_name="jit(f)/mul"}
  %b = f32[4]{0} fusion(%x), kind=kLoop, calls=%fb
  %c = f32[4]{0} fusion(%a), kind=kLoop, calls=%fc
  %d = f32[4]{0} fusion(%c, %b), kind=kLoop, calls=%fd
  %one = s32[] constant(1)
  %j = s32[] add(%i, %one)
  ROOT %t = (s32[], f32[4]{0}) tuple(%j, %d)"""


def test_kernel_chain_follows_the_longest_dependent_chain():
    kernels, depth, chain = program_size.kernel_chain(BODY.splitlines())
    # a -> c -> d wait on each other; b and the counter's add may run beside them
    assert (kernels, depth, chain) == (5, 3, ["a", "c", "d"])
    # an op whose name has digits is a kernel of the chain too; metadata naming a free op is not read as one
    more = BODY.replace("fusion(%c, %b), kind=kLoop, calls=%fd", "atan2(%c, %b)").replace(
        'metadata={op_name="jit(f)/mul"}', 'metadata={op_name="jit(f)/tuple(x)"}')
    assert program_size.kernel_chain(more.splitlines()) == (5, 3, ["a", "c", "d"])


def test_count_ops_reports_the_loop_bodys_kernels_and_depth():
    hlo = ("%fa (x: f32[4]) -> f32[4] {\n  ROOT %m = f32[4]{0} dot(%x, %x)\n}\n"
           "%body (p: (s32[], f32[4])) -> (s32[], f32[4]) {\n" + BODY + "\n}\n"
           "ENTRY %main (x: f32[4]) -> f32[4] {\n"
           "  %w = (s32[], f32[4]{0}) while(%x), condition=%cond, body=%body\n}\n")
    counts = program_size.count_ops(hlo)
    assert counts["scan_fusions"] == 4 and counts["scan_kernels"] == 5  # 4 fusions and the add
    assert counts["scan_depth"] == 3 and counts["scan_dots"] == 1
