"""The benchmark scripts' own logic that needs no timing: the kernel chain counted in HLO text, and
compare_runs' groups of runs (a sweep's seeds)."""

import json
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "benchmarks"))
import compare_runs  # noqa: E402
import kernel_profile  # noqa: E402
import program_size  # noqa: E402
import run_timeline  # noqa: E402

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


def test_report_prints_rows_whose_columns_differ(tmp_path, capsys, monkeypatch):
    """A variant whose update scan XLA unrolled has no loop body, so its row lacks the scan_* columns:
    the table shows "-" there and the JSON keeps each row as it came."""
    # importing common sets XLA_FLAGS for the GPU graphs: monkeypatch puts it back after the test
    monkeypatch.setenv("XLA_FLAGS", os.environ.get("XLA_FLAGS", ""))
    import common
    rows = [{"variant": "a", "dots": 20, "scan_depth": 33}, {"variant": "unrolled", "dots": 80}]
    common.report("ops", rows, str(tmp_path / "out.json"))
    table = capsys.readouterr().out.splitlines()
    assert table[-3].split() == ["variant", "|", "dots", "|", "scan_depth"]
    assert table[-1].split() == ["unrolled", "|", "80", "|", "-"]
    assert json.loads((tmp_path / "out.json").read_text())["rows"] == rows


def _metrics(path, target, lift_crosses_at):
    """A run's metrics.jsonl: J_lift crosses d = 89.4 at `lift_crosses_at`; eval target reward `target`."""
    rows = []
    for i, step in enumerate(range(1_000_000, 8_000_001, 1_000_000)):
        rows.append({"env_steps": step, "J/phase0": 95.0 if step >= lift_crosses_at else 50.0,
                     "threshold/phase0": 89.4, "phase_fraction/phase1": 0.5, "eval/env_steps": step,
                     "eval/target_reward": target + 0.01 * i, "eval/lift_reward": 0.9, "eval/on_target_ratio": 0.5,
                     "eval/episode_length": 500.0})
    os.makedirs(path)
    with open(os.path.join(path, "metrics.jsonl"), "w") as f:
        f.write("\n".join(json.dumps(r) for r in rows) + "\n")


def test_compare_runs_tests_each_group_against_the_first(tmp_path, capsys):
    for i, target in enumerate([0.50, 0.52, 0.54, 0.80, 0.82, 0.84, 0.9]):
        _metrics(str(tmp_path / f"run-{i}"), target, 3_000_000)
    read = lambda names: [compare_runs.summary(compare_runs.read(str(tmp_path / f"run-{i}")), 2, 4e6) for i in names]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # scipy's on groups without a spread: not passed on
        tests = compare_runs.group_tests({"A": read([0, 1, 2]), "B": read([3, 4, 5]), "A again": read([0, 1, 2]),
                                          "one": read([6])})
    target = [t for t in tests if t["key"] == "last2_mean/eval/target_reward"]
    assert [t["b"] for t in target] == ["B", "A again"], "every later group of several runs, against the first"
    higher, same = target
    assert higher["mean_b"] - higher["mean_a"] == pytest.approx(0.3) and higher["welch_t"] > 10
    assert higher["welch_p"] < 0.001 and higher["mann_whitney_p"] == pytest.approx(0.1)  # 3 vs 3: its smallest p
    assert same["welch_t"] == 0 and same["welch_p"] == 1.0 and same["mann_whitney_p"] == 1.0
    # every run's episodes 500 steps long: Welch's t is undefined, Mann-Whitney's U is not
    (length,) = [t for t in tests if t["key"] == "last2_mean/eval/episode_length" and t["b"] == "B"]
    assert length["welch_t"] is None and length["welch_p"] is None and length["mann_whitney_p"] == 1.0
    compare_runs.main([f"A={tmp_path}/run-[0-2]", f"B={tmp_path}/run-[3-5]", "--last", "2", "--tests"])
    printed = capsys.readouterr().out
    assert "last2_mean/eval/target_reward: B 0.885 vs A 0.585: Welch t=" in printed
    assert "episode_length: B 500.000 vs A 500.000: Welch: no spread in either group; Mann-Whitney U=" in printed
    with pytest.raises(SystemExit, match=r"--tests compares groups of several runs: .*got A \(3\), B \(1\)"):
        compare_runs.main([f"A={tmp_path}/run-[0-2]", f"B={tmp_path}/run-6", "--tests"])


def test_compare_runs_groups_a_sweeps_runs(tmp_path):
    for i, (target, cross) in enumerate([(0.5, 3_000_000), (0.7, 5_000_000), (0.6, 9_000_000)]):
        _metrics(str(tmp_path / f"run-00{i}"), target, cross)
    # a sweep folder also holds its own files and a program's folder: a glob keeps the runs alone
    (tmp_path / "sweep.json").write_text("{}")
    (tmp_path / "program-cmsac").mkdir()
    paths = compare_runs.expand(str(tmp_path / "*"))
    assert [os.path.basename(p) for p in paths] == ["run-000", "run-001", "run-002"]
    assert compare_runs.expand(f"{paths[2]},{paths[0]},{tmp_path / 'run-00[0-2]'}") == [paths[2], paths[0], paths[1]]
    members = [compare_runs.summary(compare_runs.read(p), last=2, after_steps=4e6) for p in paths]
    group = compare_runs.group_summary(members)
    # eight evaluations; the last two have target + 0.06 and + 0.07: their means 0.565, 0.765, 0.665
    assert group["last2_mean/eval/target_reward mean"] == pytest.approx(0.665)
    assert group["last2_mean/eval/target_reward std"] == pytest.approx(0.1)  # sample std
    # the third run never reaches d: it is counted out of the mean step, not as a zero
    assert group["runs"] == 3 and group["runs_reaching_d"] == 2
    assert group["J_lift_reaches_d_at_mean"] == 4_000_000
    assert compare_runs.group_summary(members[:1])["last2_mean/eval/target_reward std"] is None
    assert group["evaluations_averaged"] == 2
    # asked for more evaluations than a run has: it says how many it averaged
    assert compare_runs.summary(compare_runs.read(paths[0]), last=50, after_steps=4e6)["evaluations_averaged"] == 8
    # the untrained evaluation at step 0 (train.py's first line) is left out while trained ones exist
    rows = compare_runs.read(paths[0])
    untrained = dict(rows[0], env_steps=0, **{"eval/env_steps": 0, "eval/target_reward": -9.0})
    everything = compare_runs.summary([untrained] + rows, last=50, after_steps=4e6)
    assert everything["evaluations_averaged"] == 8
    assert everything["last50_mean/eval/target_reward"] == pytest.approx(0.535)
    assert compare_runs.summary([untrained], last=5, after_steps=4e6)["last5_mean/eval/target_reward"] == -9.0
    with pytest.raises(SystemExit, match="matches no run"):
        compare_runs.expand(str(tmp_path / "run-9*"))
    for not_a_run in ("run-007", "program-cmsac", "sweep.json"):
        with pytest.raises(SystemExit, match="not a run folder"):
            compare_runs.expand(str(tmp_path / not_a_run))
    # a NAME given twice would keep only its last group
    with pytest.raises(SystemExit, match="the name 'X' is given twice"):
        compare_runs.main([f"X={paths[0]}", f"X={paths[1]}"])
    with pytest.raises(SystemExit, match="give the glob '.*run-\\*'"):
        compare_runs.expand(str(tmp_path))  # a sweep's folder, named outright
    for last in ("0", "-1"):
        with pytest.raises(SystemExit, match=f"--last {last}: must be at least 1"):
            compare_runs.main([f"X={paths[0]}", "--last", last])
    with pytest.raises(SystemExit, match="its folder does not exist"):
        compare_runs.main([f"X={paths[0]}", "--plot", str(tmp_path / "nope" / "c.png")])
    (tmp_path / "drawn.png").write_bytes(b"a figure")
    with pytest.raises(SystemExit, match="it exists and is never overwritten"):
        compare_runs.main([f"X={paths[0]}", "--plot", str(tmp_path / "drawn.png")])
    assert (tmp_path / "drawn.png").read_bytes() == b"a figure"
    # a name may hold '=': the split comes where a run's path begins
    assert compare_runs._split_name(f"lr=3e-4={paths[0]},{paths[1]}") == ("lr=3e-4", "=", f"{paths[0]},{paths[1]}")
    assert compare_runs._split_name("lr=3e-4=nowhere")[0] == "lr", "no path anywhere: the first '=' (its error names it)"


def test_compare_runs_curves_keep_the_steps_every_run_has(tmp_path, capsys, monkeypatch):
    rows = lambda steps: [{"eval/env_steps": s, "y": s / 1e6} for s in steps]
    said = set()
    for _ in range(2):  # a group's panels share its steps: said once
        x, y = compare_runs._curve("g", [rows([1e6, 2e6, 3e6]), rows([1e6, 2e6])], lambda r: r["eval/env_steps"],
                                   lambda r: r["y"], said)
    assert x.tolist() == [1e6, 2e6] and y.shape == (2, 2) and y[0].tolist() == [1.0, 2.0]
    assert capsys.readouterr().err.count("keeps the 2 evaluation steps") == 1
    with pytest.raises(SystemExit, match="share no evaluation step"):
        compare_runs._curve("g", [rows([1e6]), rows([2e6])], lambda r: r["eval/env_steps"], lambda r: r["y"], said)
    # the plot of a one-run group and of a two-run group (its band) is written
    for i, target in enumerate((0.5, 0.7, 0.6)):
        _metrics(str(tmp_path / f"run-00{i}"), target, 3_000_000)
    runs = {"one": [compare_runs.read(str(tmp_path / "run-000"))],
            "two": [compare_runs.read(str(tmp_path / f"run-00{i}")) for i in (1, 2)]}
    import matplotlib.figure

    saved, savefig = [], matplotlib.figure.Figure.savefig
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda fig, *a, **k: (saved.append(fig), savefig(fig, *a, **k)))
    compare_runs.plot(runs, str(tmp_path / "curves.png"), "t")
    assert (tmp_path / "curves.png").stat().st_size > 0
    assert saved[0].get_suptitle() == "t (a group: mean of its runs, band: their min to max)", "what the band is"
    assert len({round(ax.get_position().x0, 3) for ax in saved[0].axes}) == 2, "two panels a row (one row was 13 in)"
    assert saved[0].get_size_inches()[0] <= 10.5, "a width a paper's page takes"
    long = "paper S-curve: C-MSAC and MSAC (H200), 8 seeds each, two vmapped programs of 4 seeds per algorithm"
    compare_runs.plot(runs, str(tmp_path / "curves.png"), long)
    lines = saved[1].get_suptitle().split("\n")
    assert len(lines) == 2 and max(map(len, lines)) <= compare_runs.TITLE_WIDTH, "a long title wraps, not cut"
    assert " ".join(lines) == long + " (a group: mean of its runs, band: their min to max)"
    # an MSAC group (no thresholds): no J_lift curve against C-MSAC's threshold, but its colour named
    # in the legend, the same colour as its curves in the other panels
    msac = [{k: v for k, v in r.items() if k != "threshold/phase0"} for r in runs["one"][0]]
    compare_runs.plot({"msac": [msac], **runs}, str(tmp_path / "curves.png"), "t")
    lift, _, j = saved[2].axes[:3]
    assert [len(line.get_xdata()) for line in j.lines if line.get_label().startswith("msac")] == [0]
    assert "msac: no $J_{\\mathrm{lift}}$ (no constraint phases)" in [t.get_text() for t in j.get_legend().get_texts()]
    assert j.lines[0].get_color() == lift.lines[0].get_color() and lift.lines[1].get_color() == j.lines[1].get_color()


def test_every_benchmark_script_explains_itself_and_its_defaults():
    """`--help` prints the script's docstring and each option's default (several default to GPU sizes)."""
    import glob
    import subprocess

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    scripts = sorted(p for p in glob.glob(os.path.join(root, "benchmarks", "*.py"))
                     if os.path.basename(p) not in ("common.py", "cli.py"))
    # one process for all of them (jax imports once): each script's main() under runpy, --help exits 0;
    # the options whose help is no more than their default are collected as each parser parses
    code = ("import contextlib, io, json, runpy, sys\nimport cli\nout = {}; bare = []\n"
            "parse = cli._Parser.parse_known_args\n"
            "def noting(self, *a, **k):\n"
            "    bare.extend(o for x in self._actions for o in x.option_strings[:1]\n"
            "                if x.help is None or x.help.startswith('(default'))\n"
            "    return parse(self, *a, **k)\n"
            "cli._Parser.parse_known_args = noting\n"
            "for path in sys.argv[1:]:\n"
            "    sys.argv = [path, '--help']; buf = io.StringIO(); bare = []\n"
            "    try:\n"
            "        with contextlib.redirect_stdout(buf): runpy.run_path(path, run_name='__main__')\n"
            "    except SystemExit as e: out[path] = (e.code, buf.getvalue(), bare)\n"
            "print(json.dumps(out))\n")
    proc = subprocess.run([sys.executable, "-c", code, *scripts], capture_output=True, text=True, cwd=root,
                          env={**os.environ, "PYTHONPATH": os.path.join(root, "benchmarks") + os.pathsep + root})
    assert proc.returncode == 0, proc.stderr[-2000:]
    helps = json.loads(proc.stdout.splitlines()[-1])
    assert sorted(helps) == scripts
    for path, (rc, text, bare) in helps.items():
        with open(path) as f:
            first = f.read().split("\n", 1)[0].lstrip('r"')
        assert rc in (0, None) and first in text, (path, text[:300])
        assert "(default: " in " ".join(text.split()), path  # argparse may wrap the line after "(default:"
        assert bare == [], f"{path}: options with no description: {bare}"


def test_compare_runs_reports_the_other_paths_a_run_was_evaluated_on(tmp_path):
    for i in range(2):
        _metrics(str(tmp_path / f"run-00{i}"), 0.5, 3_000_000)
    rows = compare_runs.read(str(tmp_path / "run-000"))
    square = [dict(r, **{"eval/square/target_reward": 0.1 * i}) for i, r in enumerate(rows)]  # last two: 0.6, 0.7
    members = [compare_runs.summary(square, last=2, after_steps=4e6),
               compare_runs.summary(compare_runs.read(str(tmp_path / "run-001")), last=2, after_steps=4e6)]
    assert members[0]["last2_mean/eval/square/target_reward"] == pytest.approx(0.65)
    assert "last2_mean/eval/square/target_reward" not in members[1]
    group = compare_runs.group_summary(members)  # over the runs that have it
    assert group["last2_mean/eval/square/target_reward mean"] == pytest.approx(0.65)


def test_bad_benchmark_arguments_are_refused_before_any_measurement(tmp_path):
    """Counts, --out and --variant are checked as the command line is read: a measurement never
    runs to its end only to fail writing, and a file already written is never replaced."""
    import argparse

    import cli

    assert cli.counts("256,512") == [256, 512] and cli.positive("3") == 3 and cli.nonnegative("0") == 0
    assert cli.choices(("a", "b"))("b,a") == ["b", "a"]
    # a Triton tiling as the text proto that xla_gpu_override_gemm_autotuner parses; auto: the autotuner's
    proto = cli.gemm_config("128x64x32/3/8")
    assert proto == "block_m: 128 block_n: 64 block_k: 32 num_stages: 3 num_warps: 8 num_ctas: 1"
    assert cli.gemm_text(proto) == "128x64x32/3/8" and cli.gemm_config("auto") is None
    for parse, text, message in [(cli.counts, "0", "every value must be > 0"), (cli.counts, "2,x", "such as 256,512"),
                                 (cli.gemm_config, "64x64/3", "a GEMM tiling is BMxBNxBK/STAGES/WARPS"),
                                 (cli.gemm_config, "64x48x16/3/4", "block sizes are powers of two from 16"),
                                 (cli.gemm_config, "8x64x16/3/4", "block sizes are powers of two from 16"),
                                 (cli.gemm_config, "64x64x16/0/4", "stages 1 to 8"),
                                 (cli.gemm_config, "64x64x16/3/3", "warps a power of two"),
                                 (cli.choices(("a", "b")), "a,c", r"unknown \['c'\]; choose from a,b"),
                                 (cli.choices(("a", "b")), ",", "unknown empty list"),
                                 (cli.positive, "-1", "expected an integer > 0, got -1"),
                                 (cli.nonnegative, "-1", "expected an integer >= 0")]:
        with pytest.raises(argparse.ArgumentTypeError, match=message):
            parse(text)
    done = tmp_path / "done.json"
    done.write_text("{}")
    assert cli.out_file(str(tmp_path / "new" / "x.json")) == str(tmp_path / "new" / "x.json")
    for path, message in [(tmp_path, "is a folder; name a JSON file"), (done, "exists and is never overwritten"),
                          (done / "x.json", "is a file, so")]:
        with pytest.raises(argparse.ArgumentTypeError, match=message):
            cli.out_file(str(path))
    assert done.read_text() == "{}"
    # a list value keeps its commas; a name with '=' (a ':' mistyped) is not taken as a name
    assert program_size.variant("h:algo.hidden_sizes=[16,16],algo.batch_size=8") == (
        "h", ["algo.hidden_sizes=[16,16]", "algo.batch_size=8"])
    assert program_size.variant("default") == ("default", [])
    for text in ("bf16=algo.matmul_precision=bfloat16", "bf16:algo.matmul_precision", "bf16:"):
        with pytest.raises(argparse.ArgumentTypeError):
            program_size.variant(text)
    with pytest.raises(SystemExit):  # a key the script sets itself would be overridden without a word
        cli.refuse_own_keys(["algo.batch_size=4"], {"algo.batch_size": "--batch-sizes"})
    cli.refuse_own_keys(["algo.tau=0.01"], {"algo.batch_size": "--batch-sizes"})


def test_run_timeline_splits_a_runs_chunks_into_compile_evaluations_checkpoints_and_training():
    # chunks of 100 env steps: the first compiled (5 s), evaluations at 200 and 600 (0.5 s more),
    # a checkpoint at 300 whose save shows in the next chunk's time (0.3 s more), plain chunks 1 s
    walls, last_eval, rows = [5.0, 1.5, 1.0, 1.3, 1.0, 1.5], 0, [{"env_steps": 0, "wall_s": 0.0, "eval/env_steps": 0}]
    for i, dt in enumerate(walls):
        steps = 100 * (i + 1)
        last_eval = steps if steps in (200, 600) else last_eval
        rows.append({"env_steps": steps, "wall_s": rows[-1]["wall_s"] + dt, "eval/env_steps": last_eval})
    out = run_timeline.timeline(rows, checkpoint_every=300, process_s=20.0)
    assert out["first_chunk_s"] == pytest.approx(5.0)
    assert (out["training_chunks"], out["evaluations"], out["checkpoints_seen"]) == (5, 2, 1)
    assert out["plain_chunk_median_s"] == pytest.approx(1.0)
    assert out["evaluation_extra_s"] == pytest.approx(1.0)
    assert out["checkpoint_extra_s"] == pytest.approx(0.3)
    assert out["loop_s"] == pytest.approx(11.3)
    assert out["before_loop_and_after_s"] == pytest.approx(8.7)
    # a run stopped before its first chunk (only the step-0 evaluation) is named as such
    with pytest.raises(SystemExit, match="not finished a chunk"):
        run_timeline.timeline(rows[:1], checkpoint_every=300)


def test_kernel_profile_on_a_cpu_counts_a_loops_body_and_not_the_loop_around_it():
    """On a CPU a while thunk's event spans its body's thunks: only the thunks holding no other count."""
    # one thread: a loop around two thunks, then a thunk after it; an event that starts as its parent does
    thunks = [(0, 100_000, "while.1"), (10_000, 40_000, "a"), (50_000, 90_000, "b"), (100_000, 120_000, "c"),
              (200_000, 260_000, "call.2"), (200_000, 230_000, "d")]
    assert kernel_profile.leaf_thunks(thunks) == [("a", 30.0), ("b", 40.0), ("c", 20.0), ("d", 30.0)]

    import jax
    import jax.numpy as jnp

    trips = 7
    f = jax.jit(lambda x: jax.lax.fori_loop(0, trips, lambda i, x: jnp.tanh(x @ x) * 0.5 + x, x))
    names = [name for name, _ in kernel_profile.traced_events(f, jnp.full((64, 64), 0.01))]
    assert names and not [n for n in names if n.startswith("while")], names
    # the body's thunks, once per trip, wherever the trip ran
    assert max(names.count(n) for n in set(names)) == trips, names


def test_the_tilings_a_gpu_program_got_are_read_from_its_hlo():
    """A forced tiling is checked against what the compiled program has (a GPU's HLO, as session 43's
    H200 compiled the product chain: nested GEMM fusions with their block-level configs)."""
    from common import gemm_tiles

    fusion = ('  %gemm_fusion_dot_general.{i} = f32[8,512,256]{{2,1,0}} fusion(%p, %c), kind=kCustom, '
              'backend_config={{"fusion_backend_config":{{"block_level_fusion_config":{{"num_ctas":1,'
              '"num_stages":{stages},"num_warps":"{warps}","output_tiles":[{{"sizes":["1","{m}","64"]}}]}},'
              '"kind":"__triton_nested_gemm_fusion"}}}}')
    hlo = "\n".join([fusion.format(i=0, stages=3, warps=2, m=128), fusion.format(i=1, stages=3, warps=2, m=128),
                     fusion.format(i=2, stages=2, warps=4, m=64), '  %add.1 = f32[8] add(%a, %b)',
                     '  %f = f32[8] fusion(%x), kind=kCustom, backend_config={"fusion_backend_config":{"kind":"__triton"}}'])
    assert gemm_tiles(hlo) == "1x128x64/3/2 x2, 1x64x64/2/4 x1"
    assert gemm_tiles("  %add.1 = f32[8] add(%a, %b)") is None  # a CPU's program: no Triton GEMMs
