"""How big XLA makes one gradient update: matrix products and fusions (kernels, on a GPU) in the
compiled program of one iteration's updates (G = 4), in all and inside the update scan's loop
body (what every update runs), per variant of the learner. A proxy that needs no timing: on a
GPU the update is bound by its number of small kernels, not by arithmetic.

Each --variant is NAME or NAME:key=value,key=value (config keys with --set syntax).

  python benchmarks/program_size.py --config configs/paper_ellipse_cmsac.yaml \
      --variant default --variant bf16:algo.matmul_precision=bfloat16 --out runs/bench/program_size.json
"""

from __future__ import annotations

import argparse
import gzip
import os
import re

import jax

from common import load_config, make_env, report


def _computations(hlo: str) -> dict[str, list[str]]:
    """Optimized HLO text -> {computation name: its instruction lines}."""
    comps, cur = {}, None
    for line in hlo.splitlines():
        head = re.match(r"^(?:ENTRY )?%([\w.\-]+) .*\{$", line)
        if head:
            cur = comps.setdefault(head.group(1), [])
        elif line.startswith("}"):
            cur = None
        elif cur is not None:
            cur.append(line)
    return comps


def _reach(comps: dict, name: str, into_fusions: bool = False) -> list[str]:
    """Instruction lines of `name` and of every computation it runs (while bodies and conditions,
    conditional branches, reducers; with into_fusions, fused computations too), each once."""
    seen, todo, lines = set(), [name], []
    while todo:
        c = todo.pop()
        if c in seen or c not in comps:
            continue
        seen.add(c)
        lines += comps[c]
        for line in comps[c]:
            todo += re.findall(r"(?:body|condition|to_apply|true_computation|false_computation)=%([\w.\-]+)", line)
            for branches in re.findall(r"branch_computations=\{([^}]*)\}", line):
                todo += re.findall(r"%([\w.\-]+)", branches)
            if into_fusions:
                todo += re.findall(r"calls=%([\w.\-]+)", line)
    return lines


def _count(pattern: str, lines: list[str]) -> int:
    return sum(bool(re.search(pattern, line)) for line in lines)


def count_ops(hlo: str) -> dict:
    """Dot instructions anywhere (fused or not) and fusion instructions, in optimized HLO text;
    then the same counts inside the update scan's loop body (the while loop with the most dots,
    what each update runs; its dots counted inside its fusions too)."""
    out = {"dots": len(re.findall(r"\bdot\(", hlo)), "fusions": len(re.findall(r"\bfusion\(", hlo))}
    comps = _computations(hlo)
    bodies = {m for lines in comps.values() for line in lines for m in re.findall(r"body=%([\w.\-]+)", line)}
    if bodies:
        dots = lambda body: _count(r"\bdot\(", _reach(comps, body, into_fusions=True))
        body = max(bodies, key=dots)
        inside = _reach(comps, body)
        out["scan_dots"] = dots(body)
        out["scan_fusions"] = _count(r"\bfusion\(", inside)
        out["scan_custom_calls"] = _count(r"\bcustom-call\(", inside)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--variant", action="append", default=None,
                    help="NAME or NAME:key=value,key=value (repeatable; default: default)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--hlo-dir", default=None,
                    help="also write each variant's optimized HLO there, as NAME.hlo.txt.gz")
    args = ap.parse_args()
    from cmsac_jax.training import Hyperparams, make_trainer

    variants = []
    for v in args.variant or ["default"]:
        name, _, sets = v.partition(":")
        variants.append((name, [s for s in sets.split(",") if s]))
    rows = []
    for name, sets in variants:
        cfg = load_config(args.config, args.set + sets + ["train.updates_per_step=4", "train.buffer_capacity=1000",
                                                          "train.num_envs=4"])
        trainer = make_trainer(cfg, make_env(cfg))
        hp = Hyperparams.from_config(cfg.algo)
        state = trainer.init(jax.random.PRNGKey(0), hp)
        # The buffer is an argument, not a constant: XLA would fold the gathers from a constant
        # (all-zero) buffer and merge passes that only look alike because their inputs are zeros.
        learn = jax.jit(lambda learner, replay, key: trainer.learn(learner, replay, key, hp)[0])
        hlo = learn.lower(state.learner, state.replay, jax.random.PRNGKey(1)).compile().as_text()
        if args.hlo_dir:
            os.makedirs(args.hlo_dir, exist_ok=True)
            with gzip.open(os.path.join(args.hlo_dir, f"{name}.hlo.txt.gz"), "wt") as f:
                f.write(hlo)
        rows.append({"variant": name, "sets": " ".join(sets) or "-", **count_ops(hlo)})
    report("ops in the compiled program of one iteration's G = 4 updates", rows, args.out)


if __name__ == "__main__":
    main()
