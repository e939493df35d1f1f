r"""How big XLA makes one gradient update: matrix products and fusions (kernels, on a GPU) in the
compiled program of one iteration's updates (G = 4), in all and inside the update scan's loop
body (what every update runs), per variant of the learner. A description of the program that
needs no timing, not a predictor of its time: on an H100 a change that took the chain from 38
to 33 made the update 0.89x as fast (docs/performance.md, session 34).

Each --variant is NAME or NAME:key=value,key=value (config keys with --set syntax).

  python benchmarks/program_size.py --config configs/paper_ellipse_cmsac.yaml \
      --variant default --variant bf16:algo.matmul_precision=bfloat16 --out runs/bench/program_size.json
"""

from __future__ import annotations

import gzip
import os
import re

import jax

import cli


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


# ops that launch no kernel of their own
_FREE = {"parameter", "get-tuple-element", "tuple", "bitcast", "constant", "after-all", "opt-barrier"}


def kernel_chain(lines: list[str]) -> tuple[int, int, list[str]]:
    """One computation's instruction lines -> its kernels (every op but those in _FREE counts
    one; a nested loop, conditional or call counts one), the length of its longest chain of
    kernels that each wait for the one before, and one such chain's op names, first to last
    (where several chains are as long, the first found)."""
    depth, pred, ops = {}, {}, {}
    for line in lines:
        m = re.match(r"\s*(?:ROOT )?%([\w.\-]+) = .*? ([a-z][a-z0-9\-]*)\((.*?)\)(?:, |$)", line)
        if not m:
            continue
        name, op = m.group(1), m.group(2)
        preds = [o for o in re.findall(r"%([\w.\-]+)", m.group(3)) if o in depth]
        best = max(preds, key=depth.get, default=None)
        depth[name] = (depth[best] if best else 0) + (op not in _FREE)
        pred[name], ops[name] = best, op
    if not depth:
        return 0, 0, []
    chain, name = [], max(depth, key=depth.get)
    while name:
        if ops[name] not in _FREE:
            chain.append(name)
        name = pred[name]
    return sum(op not in _FREE for op in ops.values()), max(depth.values()), chain[::-1]


def update_body(comps: dict) -> str | None:
    """The update scan's loop body among `_computations`' computations: the while body with the
    most dots (counted inside its fusions too), what each update runs; None without a loop."""
    bodies = {m for lines in comps.values() for line in lines for m in re.findall(r"body=%([\w.\-]+)", line)}
    return max(bodies, key=lambda body: _count(r"\bdot\(", _reach(comps, body, into_fusions=True)), default=None)


def count_ops(hlo: str) -> dict:
    """Dot instructions anywhere (fused or not) and fusion instructions, in optimized HLO text;
    then the same counts inside the update scan's loop body (the while loop with the most dots,
    what each update runs; its dots counted inside its fusions too), with the depth of its
    longest chain of dependent kernels (`kernel_chain`)."""
    out = {"dots": len(re.findall(r"\bdot\(", hlo)), "fusions": len(re.findall(r"\bfusion\(", hlo))}
    comps = _computations(hlo)
    body = update_body(comps)
    if body is not None:
        inside = _reach(comps, body)
        out["scan_dots"] = _count(r"\bdot\(", _reach(comps, body, into_fusions=True))
        out["scan_fusions"] = _count(r"\bfusion\(", inside)
        out["scan_custom_calls"] = _count(r"\bcustom-call\(", inside)
        out["scan_kernels"], out["scan_depth"], out["scan_chain"] = kernel_chain(comps[body])
    return out


def _gpu_target_device(path: str):
    """The one device of a deviceless GPU topology described by the target config at `path`."""
    if not os.path.isfile(path):
        raise SystemExit(f"--gpu-target {path}: no such file; benchmarks/h100_target.txtpb describes an H100")
    try:
        import jax_plugins.xla_cuda12  # noqa: F401  (the CUDA PJRT plugin, which compiles without a GPU)
    except ImportError:
        raise SystemExit(
            f"--gpu-target needs jax's CUDA plugin, installed outside the environment (README): "
            f"pip install --target /tmp/cudaplug --no-deps jax-cuda12-plugin=={jax.__version__} "
            f"jax-cuda12-pjrt=={jax.__version__}, then run with PYTHONPATH=/tmp/cudaplug")
    from jax.experimental import topologies

    # run on this machine's CPU; the plugin only compiles (registering its topology needs the CPU-only
    # platform list, or jax's start-up tries the CUDA plugin's devices and fails on a machine without them)
    jax.config.update("jax_platforms", "cpu")
    with open(path) as f:
        try:
            topology = topologies.get_topology_desc(platform="cuda", topology_name="target", topology="1x1x1",
                                                    target_config=f.read())
        except Exception as e:  # XLA's parse or topology error, named by the file that caused it
            raise SystemExit(f"--gpu-target {path}: not a GpuTargetConfigProto the CUDA plugin accepts ({e}); "
                             "see benchmarks/h100_target.txtpb for one") from None
    return topology.devices[0]


def variant(text: str) -> tuple[str, list[str]]:
    """An argparse type: NAME or NAME:key=value,key=value (a value may be a list: [16,16])."""
    import argparse

    name, colon, rest = text.partition(":")
    if not re.fullmatch(r"[A-Za-z0-9_.+-]+", name):
        raise argparse.ArgumentTypeError(f"{text!r}: NAME (letters, digits, _ . + -) comes first, then ':' and "
                                         f"the config keys, e.g. bf16:algo.matmul_precision=bfloat16")
    sets, depth, part = [], 0, ""
    for ch in rest:  # commas inside [...] belong to a list value
        depth += (ch == "[") - (ch == "]")
        if ch == "," and depth == 0:
            sets.append(part)
            part = ""
        else:
            part += ch
    sets = [x for x in sets + [part] if x]
    if colon and not sets or any("=" not in x for x in sets):
        raise argparse.ArgumentTypeError(f"{text!r}: after ':' come key=value settings separated by commas, "
                                         f"e.g. {name}:algo.matmul_precision=bfloat16")
    return name, sets


def hlo_file(text: str) -> str:
    import argparse

    if not os.path.isfile(text):
        raise argparse.ArgumentTypeError(f"{text} is not a file; name an .hlo.txt or .hlo.txt.gz that --hlo-dir wrote")
    return text


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--config", default="configs/paper_ellipse_cmsac.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--variant", action="append", default=None, type=variant,
                    help="NAME or NAME:key=value,key=value; repeatable (none given: one variant, default, at the config)")
    ap.add_argument("--runs", type=cli.positive, default=1,
                    help="R runs' updates vmapped as a sweep's program runs them, each with its own learner, "
                         "buffer, key and hyperparameters (default 1: one run, not vmapped)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--hlo-dir", default=None,
                    help="also write each variant's optimized HLO there, as NAME.hlo.txt.gz")
    ap.add_argument("--gpu-target", default=None,
                    help="compile for a GPU this machine does not have: a GpuTargetConfigProto text file, e.g. "
                         "benchmarks/h100_target.txtpb (needs the jax-cuda12-plugin package, no GPU and no "
                         "driver; XLA picks its kernels without autotuning, so the counts approximate the GPU's)")
    ap.add_argument("--from-hlo", action="append", default=[], type=hlo_file,
                    help="count a saved optimized HLO (.hlo.txt or .hlo.txt.gz, e.g. one that --hlo-dir wrote on a GPU) "
                         "instead of compiling; repeatable; prints the loop body's longest kernel chain")
    args = ap.parse_args()
    # imported here, not at the top: `common` sets the GPU graphs' XLA_FLAGS, which a module that
    # only counts HLO (as the tests import it) must leave alone
    from common import load_config, make_env, report, run_copies

    if args.from_hlo and args.gpu_target:
        raise SystemExit("--from-hlo counts a saved HLO and compiles nothing: drop --gpu-target")
    if args.from_hlo:
        rows = []
        for path in args.from_hlo:
            with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
                counts = count_ops(f.read())
            chain = counts.pop("scan_chain", [])
            print(f"{path}: longest kernel chain of the loop body ({len(chain)}):\n  " + "\n  ".join(chain))
            rows.append({"hlo": os.path.basename(path), **counts})
        report("ops in saved optimized HLO (the machine named is the one that counted, not the HLO's)", rows,
               args.out)
        return
    from cmsac_jax.training import Hyperparams, make_trainer

    target = _gpu_target_device(args.gpu_target) if args.gpu_target else None

    variants = args.variant or [("default", [])]
    own = {"train.updates_per_step": None, "train.buffer_capacity": None, "train.num_envs": None}
    cli.refuse_own_keys(args.set + [x for _, sets in variants for x in sets], own)
    rows = []
    for name, sets in variants:
        cfg = load_config(args.config, args.set + sets + ["train.updates_per_step=4", "train.buffer_capacity=1000",
                                                          "train.num_envs=4"])
        if target is not None and cfg.algo.network_kernel == "pallas":
            # on this CPU the kernels would lower for Pallas' interpreter, not Triton: nothing to count
            raise SystemExit(f"variant {name}: --gpu-target cannot count algo.network_kernel=pallas (it compiles "
                             "Pallas' CPU interpreter here); count it on a GPU with --hlo-dir")
        trainer = make_trainer(cfg, make_env(cfg))
        hp = Hyperparams.from_config(cfg.algo)
        state = trainer.init(jax.random.PRNGKey(0), hp)
        # The buffer is an argument, not a constant: XLA would fold the gathers from a constant
        # (all-zero) buffer and merge passes that only look alike because their inputs are zeros.
        if args.runs == 1:  # the hyperparameters folded in as constants, as before --runs
            learn = jax.jit(lambda learner, replay, key: trainer.learn(learner, replay, key, hp)[0])
            inputs = (state.learner, state.replay, jax.random.PRNGKey(1))
        else:  # each run's own hyperparameters, as a sweep's program has them
            learn = jax.jit(jax.vmap(lambda learner, replay, key, hp: trainer.learn(learner, replay, key, hp)[0]))
            keys = jax.random.split(jax.random.PRNGKey(1), args.runs)
            inputs = (*run_copies((state.learner, state.replay), args.runs), keys, run_copies(hp, args.runs))
        if target is not None:  # abstract inputs placed on the target's one device
            sharding = jax.sharding.SingleDeviceSharding(target)
            inputs = jax.tree.map(lambda x: jax.ShapeDtypeStruct(x.shape, x.dtype, sharding=sharding), inputs)
        hlo = learn.trace(*inputs).lower().compile().as_text()
        if args.hlo_dir:
            os.makedirs(args.hlo_dir, exist_ok=True)
            with gzip.open(os.path.join(args.hlo_dir, f"{name}.hlo.txt.gz"), "wt") as f:
                f.write(hlo)
        counts = count_ops(hlo)
        counts.pop("scan_chain", None)
        rows.append({"variant": name, "sets": " ".join(sets) or "-", "runs": args.runs, **counts})
    title = "ops in the compiled program of one iteration's G = 4 updates"
    if args.runs > 1:
        title += f", {args.runs} runs vmapped"
    if target is not None:
        title += f" (compiled here for a {target.device_kind} it does not have, without autotuning)"
    report(title, rows, args.out)


if __name__ == "__main__":
    cli.run(main)
