"""Compilation of the programs a training run calls (the chunk, the evaluation, init), each way
train.py can meet them, each in a fresh process (XLA keeps compiled programs in memory):

  sequential   one after another, no persistent cache (what the runner did before session 7)
  concurrent   all at once in threads, as the runner does now, no persistent cache
  cold         concurrent, into an empty persistent cache (train.py's first run of a config)
  warm         concurrent, from that cache (any later run of the config: another seed, a resume)

  python benchmarks/compile_time.py --config configs/paper_ellipse_cmsac.yaml --out runs/bench/compile_time.json
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import cli

HERE = os.path.dirname(os.path.abspath(__file__))
MODES = ("sequential", "concurrent", "cold", "warm")


def measure(config: str, sets: list[str], mode: str, cache: str | None, eval_programs: str) -> dict:
    """In this process: build the runner's programs and compile them the `mode` way. eval_programs
    "parts": the evaluation's parts as programs of their own (the runner's way on a GPU since
    session 47); "one": the evaluation as one program (`trainer.evaluate`, the runner's way on a
    CPU); "auto": the runner's way on this machine."""
    import jax

    if cache:
        jax.config.update("jax_compilation_cache_dir", cache)
    else:
        jax.config.update("jax_enable_compilation_cache", False)
    from common import load_config, make_env
    from cmsac_jax import parallel
    from cmsac_jax.runner import compile_programs, eval_parts_apart, loop_programs
    from cmsac_jax.training import Hyperparams
    from train import trainer_factory

    apart = eval_parts_apart() if eval_programs == "auto" else eval_programs == "parts"
    t0 = time.perf_counter()
    cfg = load_config(config, sets)
    trainer = trainer_factory(cfg)(cfg, make_env(cfg))  # with train.eval_trajectories, as train.py builds it
    init_args = (jax.random.PRNGKey(0), Hyperparams.from_config(cfg.algo))
    abstract, _, init, chunk, evaluate = parallel.compile_loop(parallel.make_mesh(cfg.train), trainer, False,
                                                               init_args, eval_apart=apart)
    programs = loop_programs(abstract, init, chunk, evaluate, init_args, jax.random.PRNGKey(1))
    eval_programs = "parts" if len(evaluate) > 1 else "one"  # no train.eval_trajectories: one either way
    setup_s = time.perf_counter() - t0
    row = {"mode": mode, "eval_programs": eval_programs, "setup_s": setup_s, **{f"{name}_s": None for name in programs}}
    if mode == "sequential":
        for name, program in programs.items():
            row[f"{name}_s"] = compile_programs({name: program})[1]
        row["total_s"] = sum(row[f"{n}_s"] for n in programs)
    else:
        row["total_s"] = compile_programs(programs)[1]
    return row


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--modes", default=",".join(MODES), help="comma-separated subset of the modes above")
    ap.add_argument("--eval-programs", choices=("parts", "one", "auto"), default="auto",
                    help="parts: the evaluation's parts (the training path's, and train.eval_trajectories') "
                         "as programs of their own; one: as one program; auto: as train.py compiles them on "
                         "this machine (parts on a GPU, one on a CPU: cmsac_jax.runner.eval_parts_apart)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)  # "mode:cache" (internal)
    args = ap.parse_args()
    if args.child:
        mode, cache = args.child.split(":", 1)
        print(json.dumps(measure(args.config, args.set, mode, cache or None, args.eval_programs)))
        return
    from common import report

    modes = args.modes.split(",")
    unknown = [m for m in modes if m not in MODES]
    if unknown or ("warm" in modes and "cold" not in modes):
        sys.exit(f"--modes: {unknown or 'warm'}: choose from {', '.join(MODES)} (warm needs cold first)")
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        for mode in modes:
            sets = [a for s in args.set for a in ("--set", s)]
            cmd = [sys.executable, os.path.join(HERE, "compile_time.py"), "--config", args.config, *sets,
                   "--eval-programs", args.eval_programs,
                   "--child", f"{mode}:{cache if mode in ('cold', 'warm') else ''}"]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode != 0:
                sys.exit(f"{mode} failed:\n{proc.stderr[-3000:]}")
            rows.append(json.loads(proc.stdout.strip().splitlines()[-1]))
            print(f"{mode:>11s}: {rows[-1]['total_s']:.1f} s", flush=True)
    how = sorted({{"one": "one program", "parts": "its parts apart"}[row["eval_programs"]] for row in rows})
    report(f"compiling chunk + evaluate + init ({args.config}; the evaluation as {', '.join(how)})", rows,
           args.out)


if __name__ == "__main__":
    cli.run(main)
