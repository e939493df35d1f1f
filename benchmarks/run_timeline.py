r"""Where a finished run's wall-clock time went, from its metrics.jsonl (and paper_run.sh's
timing.json): compilation, the chunks at a plain chunk's median, what the chunks with an
evaluation or after a checkpoint took beyond that median, and the process time outside the
chunk loop (imports, scene, compilation, init, the step-0 evaluation, the last checkpoint).

A run whose summary.json has `compile_s` compiled its programs before the loop (the runner
does since session 7): every chunk is a training chunk. Older runs compiled inside their first
chunk, which is then reported apart as `first_chunk_s`.

The runner stamps each row's wall_s after that chunk's evaluation and before its checkpoint, so
a checkpoint's time lands in the next row; a row evaluated at its own env step carries
eval/env_steps == env_steps.

Given a run folder, it reads metrics.jsonl, timing.json (if paper_run.sh wrote one) and
train.checkpoint_every from config.yaml; given a metrics file, pass the other two:

  python benchmarks/run_timeline.py runs/paper-ellipse-cmsac
  python benchmarks/run_timeline.py docs/bench/h100-2026-12-14-s6/paper_seed0_default_metrics.jsonl \
      --timing docs/bench/h100-2026-12-14-s6/paper_seed0_default_timing.json --checkpoint-every 5000000
"""

from __future__ import annotations

import json
import os

import numpy as np
import yaml

import cli
from compare_runs import read


def timeline(rows: list[dict], checkpoint_every: int | None, process_s: float | None = None,
             compile_s: float | None = None) -> dict:
    """Seconds per part of the run, from its metrics rows (the step-0 row first). A chunk that
    both evaluated and followed a checkpoint counts as an evaluation. compile_s: the summary's
    (compiled before the loop); None: the first chunk compiled."""
    chunks = [r for r in rows if r["env_steps"] > 0]
    if not chunks:
        raise SystemExit("run_timeline.py: the run has not finished a chunk yet (its metrics hold only the "
                         "step-0 evaluation); time it once it has trained")
    if not any("eval/env_steps" in r for r in chunks):
        raise SystemExit("run_timeline.py: the metrics carry no eval/env_steps (a run from an older runner), so "
                         "the chunks that evaluated cannot be told apart")
    deltas = np.diff([0.0] + [r["wall_s"] for r in chunks])  # per chunk; the loop starts at wall_s 0
    evaluated = np.array([r.get("eval/env_steps") == r["env_steps"] for r in chunks])
    after_ckpt = np.zeros(len(chunks), bool)
    if checkpoint_every:
        steps = [0] + [r["env_steps"] for r in chunks]
        crossed = [a // checkpoint_every != b // checkpoint_every for a, b in zip(steps[:-1], steps[1:])]
        after_ckpt[1:] = crossed[:-1]  # the checkpoint written after chunk i shows in chunk i + 1's time
    # chunks timed as training: all of them, or all but the first when it compiled the program
    rest = np.arange(len(chunks)) >= (0 if compile_s is not None else 1)
    plain = rest & ~evaluated & ~after_ckpt
    if not plain.any():
        raise SystemExit("run_timeline.py: no chunk without an evaluation or a checkpoint to take a plain "
                         "chunk's time from; the run is too short for this split")
    median = float(np.median(deltas[plain]))
    out = {"compile_s": compile_s} if compile_s is not None else {"first_chunk_s": float(deltas[0])}
    out.update({
        "training_chunks": int(rest.sum()),
        "plain_chunk_median_s": median,
        "chunks_at_median_s": median * int(rest.sum()),
        "evaluations": int((rest & evaluated).sum()),
        "evaluation_extra_s": float(np.sum(deltas[rest & evaluated] - median)),
        "checkpoints_seen": int((rest & after_ckpt & ~evaluated).sum()),
        "checkpoint_extra_s": float(np.sum(deltas[rest & after_ckpt & ~evaluated] - median)),
        "loop_s": float(chunks[-1]["wall_s"]),
    })
    if process_s is not None:
        out["process_s"] = process_s
        out["before_loop_and_after_s"] = process_s - out["loop_s"]
    return out


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("run", help="a run folder, or its metrics.jsonl")
    ap.add_argument("--timing", default=None,
                    help="paper_run.sh's timing.json (for the time outside the loop; default: the run folder's)")
    ap.add_argument("--checkpoint-every", type=int, default=None,
                    help="the run's train.checkpoint_every (default: the run folder's config.yaml; without "
                         "either, checkpoints count as plain chunks)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    if not os.path.exists(args.run):
        raise SystemExit(f"error: {args.run} does not exist; name a run folder made by train.py, or its metrics.jsonl")
    folder = args.run if os.path.isdir(args.run) else None
    here = folder or os.path.dirname(os.path.abspath(args.run))  # a metrics file may sit in its run folder
    timing, every = args.timing, args.checkpoint_every
    if folder and timing is None and os.path.isfile(os.path.join(folder, "timing.json")):
        timing = os.path.join(folder, "timing.json")
    if folder and every is None and os.path.isfile(os.path.join(folder, "config.yaml")):
        with open(os.path.join(folder, "config.yaml")) as f:
            every = yaml.safe_load(f)["train"]["checkpoint_every"]
    process_s, compile_s = None, None
    if os.path.isfile(os.path.join(here, "summary.json")):
        with open(os.path.join(here, "summary.json")) as f:
            compile_s = json.load(f).get("compile_s")
    if timing:
        with open(timing) as f:
            process_s = json.load(f)["process_s"]
    out = timeline(read(args.run), every, process_s, compile_s)
    for k, v in out.items():
        print(f"{k:>22s}  {v:.2f}" if isinstance(v, float) else f"{k:>22s}  {v}")
    if args.out:
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        with open(args.out, "w") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    cli.run(main)
