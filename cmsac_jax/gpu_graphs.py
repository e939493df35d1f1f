"""The XLA flags that `train.py`, `evaluate.py` and the benchmarks run under on a GPU: XLA's CUDA
graphs with concurrent scheduling (FLAGS), and XLA's dot merger off (PROGRAM_FLAGS).

On a GPU, XLA already records runs of kernels as CUDA graphs (command buffers). These flags
also put while loops and conditionals in the graphs (the update scan, the cond that skips
updates before `learning_starts`), and build each graph from the kernels' data dependencies
instead of as one chain, so kernels that do not depend on each other (the target and online
passes, the per-parameter Adam steps, the bias reductions) run at the same time on the GPU's
many SMs. Each kernel of a batch-512 update fills only part of an H100.

Measured on an H100 in session 8 (docs/performance.md): 4,606 -> 5,632 updates/s at batch 512,
the paper config's chunk 1.93 -> 1.74 s, the paper run 183.0 -> 169.9 s (8.3 s of the 13.1 s
saved were in the chunks), with a final evaluation as good as the runs at XLA's defaults (one
seed). Graphs of while loops *without* the concurrent scheduling were slower (the chunk 1.93 ->
2.20 s), so the three flags go together.

The dot merger (on in XLA by default, up to 32 MB) merges products that share an operand into
one larger product. With it off, the update moves fewer bytes (by the count of
docs/bench/cpu-2026-12-24-s48/fusion_bytes.txt) and a 16-run sweep stays within 4x one run's
time on an H100: measured in session 49 (docs/performance.md), 5,696 -> 6,019 updates/s alone,
and with algo.critic_inputs=per_critic_selected (the default since) 6,390 /s and the sweep's 16
runs at 3.80x one run's against 4.48x. The numbers are the same up to float rounding, and the
learning curves of two paper runs fell within the nine default seeds' spread.

  CMSAC_GPU_GRAPHS   `off` (or 0, false, no, none): the graphs' FLAGS are not added (the
                     profiler sees each kernel only then: benchmarks/kernel_profile.py);
                     PROGRAM_FLAGS still are, so the program is the one that trains. Unset,
                     empty or anything else: both
  XLA_FLAGS          a flag named there keeps the user's value; the others are added. A path
                     to a file of flags (a value not starting with '-') is left alone.
                     XLA_FLAGS=--xla_gpu_dot_merger_threshold_mb=32 puts XLA's dot merger back.

The command-buffer list is the one measured: it names its command types in full rather than
adding WHILE and CONDITIONAL to XLA's default list, so types that XLA's list may hold beyond
these (e.g. dynamic-slice fusions in newer XLA) are not in the graphs.

On a CPU the flags do nothing. They are read when jax starts its backend, so `enable` must run
before the first computation of the process (train.py and evaluate.py call it first thing).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

ENV_VAR = "CMSAC_GPU_GRAPHS"
OFF = ("off", "0", "false", "no", "none")
FLAGS = (
    "--xla_gpu_enable_command_buffer=FUSION,CUBLAS,CUBLASLT,CUSTOM_CALL,CUDNN,CONDITIONAL,WHILE",
    "--xla_gpu_graph_min_graph_size=1",
    "--xla_gpu_command_buffer_scheduling_mode=CONCURRENT",
)
PROGRAM_FLAGS = ("--xla_gpu_dot_merger_threshold_mb=0",)


def _name(flag: str) -> str:
    return flag.split("=", 1)[0].lstrip("-")


def add_flags(xla_flags: str, flags: Sequence[str]) -> str:
    """`xla_flags` with each of `flags` added unless it names that flag already. A value not
    starting with '-' is returned as it is: XLA reads it as the path of a file of flags, the
    user's own."""
    if xla_flags.strip() and not xla_flags.strip().startswith("-"):
        return xla_flags
    present = {_name(f) for f in xla_flags.split()}
    return " ".join([xla_flags.strip(), *(f for f in flags if _name(f) not in present)]).strip()


def merged_flags(xla_flags: str, setting: str = "") -> str:
    """`xla_flags` with PROGRAM_FLAGS and FLAGS added (`add_flags`); `setting` off: PROGRAM_FLAGS
    only."""
    graphs = () if setting.strip().lower() in OFF else FLAGS
    return add_flags(xla_flags, (*PROGRAM_FLAGS, *graphs))


def enable() -> str:
    """Sets XLA_FLAGS for this process (and its children) as `merged_flags` says; returns it."""
    flags = merged_flags(os.environ.get("XLA_FLAGS", ""), os.environ.get(ENV_VAR, ""))
    if flags:
        os.environ["XLA_FLAGS"] = flags
    return flags
