"""train.py end to end on configs/smoke.yaml: the run folder, refusal to overwrite, exact resume."""

import json
import os
import re
import shutil

import jax
import pytest

from conftest import ROOT, run_cli
from cmsac_jax.runner import KILL_AT_ENV_VAR, WALL_CLOCK_KEYS, read_metrics

REQUIRED = ["env_steps", "episodes", "wall_s", "env_steps_per_s", "train/return_phase0", "train/return_phase1",
            "eval/return_phase0", "eval/return_phase1", "eval/target_reward", "eval/lift_reward",
            "eval/on_target_ratio", "J/phase0", "phase_fraction/phase0", "phase_fraction/phase1",
            "alpha/agent0", "loss/critic", "loss/actor",
            "eval/square/target_reward", "eval/square/return_phase1"]  # smoke.yaml's train.eval_trajectories


def _strip(rows):
    return [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in rows]


def test_smoke_run_leaves_a_complete_run_folder(smoke_run):
    out, proc = smoke_run
    for name in ("config.yaml", "metrics.jsonl", "summary.json", "learning_curve.png", "learning_curve.pdf"):
        assert (out / name).is_file(), name
    assert (out / "learning_curve.pdf").read_bytes().startswith(b"%PDF"), "the vector copy a paper takes"
    rows = read_metrics(str(out / "metrics.jsonl"))
    assert rows[-1]["env_steps"] == 1600
    for key in REQUIRED:
        assert key in rows[-1], key
    assert os.path.getsize(out / "learning_curve.png") > 10_000
    steps = sorted(int(d) for d in os.listdir(out / "checkpoints") if d.isdigit())
    assert steps and steps[-1] == 1600
    summary = json.loads((out / "summary.json").read_text())
    assert summary["env_steps"] == 1600 and "eval/target_reward" in summary["final"]
    assert summary["compile_s"] > 0  # compiled ahead of the loop, timed apart from it
    assert "--xla_gpu_command_buffer_scheduling_mode=CONCURRENT" in summary["xla_flags"]  # gpu_graphs, by default
    # 'compiled ... in N s', or 'loaded ... from the compilation cache in N s' when a rerun of the
    # suite finds every program in its cache
    assert re.search(r"^(compiled|loaded) the training and evaluation programs (from the compilation cache )?in "
                     r"[0-9.]+ s", proc.stderr, re.M)
    assert "done:" in proc.stdout and "eval/square/target_reward=" in proc.stdout


def _best_row(rows):
    """The evaluation after training began with the highest target reward (the first of a tie)."""
    evaluated = [r for r in rows if r["env_steps"] > 0 and r["eval/env_steps"] == r["env_steps"]]
    return max(evaluated, key=lambda r: r["eval/target_reward"])  # max keeps the first of equals


def test_the_best_evaluation_keeps_its_actor(smoke_run):
    """<run>/best/ holds the actor of the best evaluation: the same actor as the full checkpoint
    of that step (smoke.yaml checkpoints every evaluated step), and summary.json names it."""
    import evaluate

    out, proc = smoke_run
    best = _best_row(read_metrics(str(out / "metrics.jsonl")))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["best"] == {"env_steps": best["env_steps"], "metric": "eval/target_reward",
                               "value": best["eval/target_reward"], "since_env_steps": 0}
    assert sorted(os.listdir(out / "best")) == [str(best["env_steps"])]
    assert f"best: eval/target_reward={best['eval/target_reward']:.4g} at env step {best['env_steps']}" in proc.stdout
    chosen, same = evaluate.load_run(str(out), "best", "smoke"), evaluate.load_run(str(out), best["env_steps"], "smoke")
    assert chosen.step == best["env_steps"] and chosen.best == {"metric": "eval/target_reward",
                                                                 "value": best["eval/target_reward"]}
    for a, b in zip(jax.tree.leaves(chosen.actor), jax.tree.leaves(same.actor)):
        assert (a == b).all()


def test_the_learning_curve_marks_the_best_evaluation(tmp_path, saved_figures):
    from cmsac_jax.runner import plot_learning_curves

    figures = saved_figures
    rows = [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": 0.1 * s} for s in (0, 400, 800)]
    plot_learning_curves({"run": rows}, str(tmp_path / "a.png"), ("lift",), best={"run": 400})
    panel = figures[0].axes[0]
    assert [t.get_text() for t in panel.get_legend().get_texts()] == ["phase 0 (lift)", "best/ (env step 400)"]
    assert list(panel.lines[-1].get_xdata()) == [400, 400], "a vertical line at the best evaluation's step"


def test_a_length_far_from_whole_chunks_is_noted(smoke_run):
    import dataclasses

    from cmsac_jax import config as config_lib
    from cmsac_jax.run_dir import length_note

    _, proc = smoke_run
    assert "training cmsac on tray_balance/ellipse" in proc.stderr and "note:" not in proc.stderr  # 1,600: 4 chunks
    cfg = config_lib.load(os.path.join(smoke_run[0], "config.yaml"))
    short = dataclasses.replace(cfg, train=dataclasses.replace(cfg.train, total_env_steps=10))
    assert length_note(short).endswith("= 400 env steps: this trains 400")
    nearly = dataclasses.replace(cfg, train=dataclasses.replace(cfg.train, total_env_steps=1500))
    assert length_note(nearly) is None  # 1,600 is within 10%


def test_existing_run_folder_is_refused(smoke_run):
    out, _ = smoke_run
    before = (out / "metrics.jsonl").read_text()
    proc = run_cli("-X", "importtime", "train.py", "--config", "configs/smoke.yaml", "--out", str(out), "--no-progress")
    assert proc.returncode == 2
    assert "already exists and is never overwritten" in proc.stderr and "--resume" in proc.stderr
    assert (out / "metrics.jsonl").read_text() == before
    # refused before the simulator or jax is loaded (seconds of imports), let alone a program compiled
    imported = {line.rsplit("|", 1)[1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}
    assert "cmsac_jax.run_dir" in imported and not imported & {"jax", "mujoco", "brax", "orbax.checkpoint"}


def test_a_sweeps_resume_with_a_changed_key_is_refused_before_jax_is_imported(tmp_path):
    from cmsac_jax import config as config_lib

    out = tmp_path / "seeds"
    out.mkdir()
    cfg = config_lib.load(os.path.join(ROOT, "configs", "smoke.yaml"), ["sweep.seed=[0,1]"])
    (out / "config.yaml").write_text(config_lib.dump(cfg))
    proc = run_cli("-X", "importtime", "train.py", "--out", str(out), "--resume", "--set", "sweep.seed=[0,1,2]",
                   "--no-progress")
    assert proc.returncode == 2
    assert "sweep.seed is [0, 1, 2] here but [0, 1] in the run" in proc.stderr, proc.stderr  # as --set names it
    imported = {line.rsplit("|", 1)[1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}
    assert "cmsac_jax.run_dir" in imported and not imported & {"jax", "mujoco", "brax", "orbax.checkpoint"}
    assert os.listdir(out) == ["config.yaml"]


@pytest.fixture(scope="module")
def killed_and_resumed(smoke_run, tmp_path_factory):
    """A smoke run killed (SIGKILL) once the line and checkpoint of env step 1200 are written; its
    1200 checkpoint is then damaged, as a kill inside a save leaves it, and the run resumed: it
    must skip that checkpoint, restore 800's and drop the 1200 line written after it."""
    out = tmp_path_factory.mktemp("killed") / "run"
    args = ["train.py", "--config", "configs/smoke.yaml", "--out", str(out), "--no-progress"]
    proc = run_cli(*args, env={KILL_AT_ENV_VAR: "1200"})
    assert proc.returncode == -9
    assert read_metrics(str(out / "metrics.jsonl"))[-1]["env_steps"] == 1200
    steps = sorted(int(d) for d in os.listdir(out / "checkpoints") if d.isdigit())
    assert steps[-2:] == [800, 1200], steps
    for root, _, files in os.walk(out / "checkpoints" / "1200" / "state"):
        for f in files:
            p = os.path.join(root, f)
            if os.path.getsize(p) > 0 and not f.startswith("_"):
                with open(p, "r+b") as fh:
                    fh.truncate(os.path.getsize(p) // 2)
    return out, run_cli("train.py", "--out", str(out), "--resume", "--no-progress", check=True)


def test_resume_is_exact(smoke_run, killed_and_resumed):
    """Killed, then resumed from an earlier checkpoint than its last line: the same lines as the
    unbroken run."""
    out, _ = killed_and_resumed
    reference = _strip(read_metrics(str(smoke_run[0] / "metrics.jsonl")))
    assert _strip(read_metrics(str(out / "metrics.jsonl"))) == reference


def test_resume_keeps_the_best_of_the_unbroken_run(smoke_run, killed_and_resumed):
    out, _ = killed_and_resumed
    reference = json.loads((smoke_run[0] / "summary.json").read_text())["best"]
    assert json.loads((out / "summary.json").read_text())["best"] == reference
    assert sorted(os.listdir(out / "best")) == [str(reference["env_steps"])]


def test_resume_skips_a_damaged_checkpoint(killed_and_resumed):
    _, proc = killed_and_resumed
    assert re.search(r"checkpoint step 1200 in .* is damaged", proc.stderr), proc.stderr
    assert "moved damaged step(s) [1200]" in proc.stderr
    assert re.search(r"^resuming .* from env step 800$", proc.stderr, re.M), proc.stderr
    # the reads still in flight when orbax gave up on the step print nothing (they used to print
    # over a hundred tracebacks, across these lines)
    assert "Traceback" not in proc.stderr and "Event loop is closed" not in proc.stderr, proc.stderr


def test_resume_of_a_finished_run_compiles_and_rewrites_nothing(smoke_run, tmp_path):
    out = tmp_path / "finished"
    shutil.copytree(smoke_run[0], out)
    names = ("config.yaml", "metrics.jsonl", "summary.json", "learning_curve.png", "learning_curve.pdf")
    before = {p: (out / p).read_bytes() for p in names}
    proc = run_cli("train.py", "--out", str(out), "--resume", "--no-progress", check=True)
    assert "already trained to env step 1600" in proc.stderr and "train.total_env_steps" in proc.stderr
    assert "compiled" not in proc.stderr and "done:" in proc.stdout
    assert {p: (out / p).read_bytes() for p in names} == before
    # killed between the figure's PNG and its PDF: the figure is drawn again, the rest left as it is
    (out / "learning_curve.pdf").unlink()
    run_cli("train.py", "--out", str(out), "--resume", "--no-progress", check=True)
    assert (out / "learning_curve.pdf").read_bytes().startswith(b"%PDF")
    assert (out / "summary.json").read_bytes() == before["summary.json"]
    # killed after its last checkpoint, before summary.json; resumed with a shorter length, which trains nothing
    (out / "summary.json").unlink()
    proc = run_cli("train.py", "--out", str(out), "--resume", "--no-progress", "--set", "train.total_env_steps=800",
                   check=True)
    assert "already trained to env step 1600 (train.total_env_steps=800)" in proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["env_steps"] == 1600 and summary["compile_s"] is None
    assert summary["final"] == json.loads(before["summary.json"])["final"]
    assert summary["best"] == json.loads(before["summary.json"])["best"], "read back from best/"
    assert {p: (out / p).read_bytes() for p in ("config.yaml", "metrics.jsonl")} == {
        p: before[p] for p in ("config.yaml", "metrics.jsonl")}


def test_resume_with_other_shapes_is_refused(smoke_run, tmp_path):
    """A config.yaml edited by hand to other shapes: the checkpoint's own shape check refuses it."""
    out = tmp_path / "shapes"
    shutil.copytree(smoke_run[0], out)
    text = (out / "config.yaml").read_text()
    hidden = "hidden_sizes:\n  - 32\n  - 32\n"
    assert hidden in text, text
    (out / "config.yaml").write_text(text.replace(hidden, "hidden_sizes:\n  - 16\n  - 16\n"))
    proc = run_cli("train.py", "--out", str(out), "--resume", "--no-progress")
    assert proc.returncode == 2
    assert "does not fit this config" in proc.stderr and "checkpoint has float32" in proc.stderr


def test_resume_with_a_changed_learner_is_refused_before_anything_is_written(smoke_run, tmp_path):
    """The hyperparameters come back from the checkpoint, so a changed one would not take effect."""
    out = tmp_path / "changed"
    shutil.copytree(smoke_run[0], out)
    before = {p: (out / p).read_bytes() for p in ("config.yaml", "metrics.jsonl", "summary.json")}
    proc = run_cli("train.py", "--config", "configs/smoke.yaml", "--out", str(out), "--resume", "--no-progress",
                   "--set", "algo.gamma=0.5", "--set", "train.total_env_steps=2400")
    assert proc.returncode == 2
    assert "algo.gamma is 0.5 here but 0.99 in the run" in proc.stderr, proc.stderr
    assert "total_env_steps is" not in proc.stderr  # allowed to change: not named as a problem
    assert "another --out" in proc.stderr and "compiled" not in proc.stderr
    assert {p: (out / p).read_bytes() for p in before} == before


def test_resume_may_change_only_the_length_devices_and_schedule(smoke_run):
    import dataclasses

    from cmsac_jax import config as config_lib
    from cmsac_jax.run_dir import RESUME_MAY_CHANGE, RunError, check_resume_config

    out = str(smoke_run[0])
    cfg = config_lib.load(os.path.join(out, "config.yaml"))
    check_resume_config(out, cfg)
    longer = dataclasses.replace(cfg, train=dataclasses.replace(cfg.train, total_env_steps=10 ** 6, devices=1,
                                                                eval_every=123, checkpoint_every=456))
    check_resume_config(out, longer)
    assert "train.total_env_steps" in RESUME_MAY_CHANGE and "train.seed" not in RESUME_MAY_CHANGE
    for section, change, named in [("algo", {"actor_lr": 1.0}, "algo.actor_lr"), ("train", {"seed": 7}, "train.seed"),
                                   ("env", {"trajectory": "square"}, "env.trajectory"),
                                   ("sweep", {"axes": {"seed": (0, 1)}}, "sweep.seed")]:  # as --set names an axis
        changed = dataclasses.replace(cfg, **{section: dataclasses.replace(getattr(cfg, section), **change)})
        with pytest.raises(RunError, match=re.escape(named + " is ")):
            check_resume_config(out, changed)


def test_a_changed_section_and_a_swept_key_are_named_plainly(smoke_run, tmp_path):
    """An emptied section is named by the keys it lost (not once more as a whole), and a key that
    the run sweeps says that it is an axis there."""
    import dataclasses

    from cmsac_jax import config as config_lib
    from cmsac_jax.run_dir import RunError, check_resume_config

    cfg = config_lib.load(os.path.join(smoke_run[0], "config.yaml"))
    out = tmp_path / "sweep"
    out.mkdir()
    swept = dataclasses.replace(cfg, sweep=dataclasses.replace(cfg.sweep, axes={"algo.actor_lr": (1e-3, 3e-4)}))
    (out / "config.yaml").write_text(config_lib.dump(swept))
    other_lr = dataclasses.replace(cfg, algo=dataclasses.replace(cfg.algo, actor_lr=1e-2))  # and no sweep
    with pytest.raises(RunError) as e:
        check_resume_config(str(out), other_lr)
    message = str(e.value)
    assert "sweep.algo.actor_lr is '(unset)' here but [0.001, 0.0003] in the run" in message, message
    assert "sweep.axes is" not in message
    assert f"algo.actor_lr is 0.01 here but {cfg.algo.actor_lr!r} in the run (a sweep axis there" in message


def test_run_folders_are_refused_or_taken_as_they_are(tmp_path):
    """An empty folder holds nothing to lose; a file, a folder that is not a run, and one run of
    a sweep are refused with the fix that applies to each."""
    from cmsac_jax.run_dir import RunError, check_not_sweep_part, prepare_run_dir

    (tmp_path / "empty").mkdir()
    prepare_run_dir(str(tmp_path / "empty"), resume=False)
    (tmp_path / "empty" / "config.yaml.tmp").write_text("tr")  # a kill while a new run wrote its first file
    prepare_run_dir(str(tmp_path / "empty"), resume=False)
    (tmp_path / "file").write_text("x")
    for resume in (False, True):
        with pytest.raises(RunError, match="is a file"):
            prepare_run_dir(str(tmp_path / "file"), resume)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("x")
    with pytest.raises(RunError, match="never overwritten: choose another folder with --out$"):
        prepare_run_dir(str(tmp_path / "other"), resume=False)
    with pytest.raises(RunError, match="does not exist; drop --resume"):
        prepare_run_dir(str(tmp_path / "nope"), resume=True)
    sweep = tmp_path / "sweep"
    (sweep / "run-001").mkdir(parents=True)
    (sweep / "config.yaml").write_text("sweep:\n  axes:\n    train.seed: [0, 1]\n")
    for part in ("run-001", "program-msac"):
        with pytest.raises(RunError, match=f"part of the sweep {sweep}.*python train.py --out {sweep} --resume"):
            check_not_sweep_part(str(sweep / part))
    check_not_sweep_part(str(sweep))
    (sweep / "run-001" / "config.yaml").write_text("x")  # a new run into a sweep's run: the fix is the sweep's
    with pytest.raises(RunError, match=f"never overwritten: it is part of the sweep {sweep} \\(continue it with "
                                       f"--out {sweep} --resume\\)"):
        prepare_run_dir(str(sweep / "run-001"), resume=False)
    (sweep / "config.yaml").write_text("sweep:\n  axes: {}\n")
    check_not_sweep_part(str(sweep / "run-001"))  # a plain run's folder may be named run-001


def test_resuming_one_run_of_a_sweep_points_at_the_sweep(smoke_run, tmp_path):
    sweep = tmp_path / "seeds"
    (sweep / "run-000").mkdir(parents=True)
    text = (smoke_run[0] / "config.yaml").read_text()
    (sweep / "run-000" / "config.yaml").write_text(text)
    assert "sweep:\n  axes: {}\n" in text
    (sweep / "config.yaml").write_text(text.replace("axes: {}", "axes:\n    train.seed: [0, 1]"))
    proc = run_cli("train.py", "--out", str(sweep / "run-000"), "--resume", "--no-progress", timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert f"resume the whole sweep: python train.py --out {sweep} --resume" in proc.stderr
    assert sorted(os.listdir(sweep / "run-000")) == ["config.yaml"]


def test_a_ctrl_c_inside_a_save_is_held_until_the_save_has_started():
    import signal

    from cmsac_jax.interrupts import held_interrupt

    # Python's own handler, as in a terminal: a pytest started in the background (`pytest &` in a
    # script) inherits SIGINT ignored, and Python then leaves it so
    outer = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        done = []
        with pytest.raises(KeyboardInterrupt):
            with held_interrupt():
                os.kill(os.getpid(), signal.SIGINT)
                done.append("the block ran on")
        assert done == ["the block ran on"]
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, outer)


def test_a_sigterm_raises_nothing_where_it_lands_and_stops_at_the_next_check(monkeypatch):
    """An exception raised by the handler itself could be dropped (in a garbage collector
    callback of jax's, Python prints it and goes on: the run trained to its end) or crash the
    process (in a C extension's import): the handler only notes the SIGTERM."""
    import signal
    import time

    from cmsac_jax import interrupts

    monkeypatch.setattr(interrupts, "_requested", [])
    outer = signal.getsignal(signal.SIGTERM)
    try:
        interrupts.stop_on_sigterm()
        interrupts.raise_if_stopped()  # none yet
        assert (interrupts.exit_status(), interrupts.stop_signal()) == (130, "Ctrl-C")
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.05)  # the handler has run: nothing was raised
        with pytest.raises(KeyboardInterrupt):
            interrupts.raise_if_stopped()
        assert (interrupts.exit_status(), interrupts.stop_signal()) == (143, "SIGTERM"), "as a shell reports it"
    finally:
        signal.signal(signal.SIGTERM, outer)


class _Blocking:
    """A program whose compile blocks until `release` is set, as XLA's does for up to a minute on a
    2-core CPU (in a thread of its own, holding no GIL)."""

    def __init__(self):
        import threading

        self.started, self.release = threading.Event(), threading.Event()

    def lower(self, *args):
        return self

    def compile(self):
        self.started.set()
        self.release.wait(30)
        return "compiled"


@pytest.mark.parametrize("stop_signal", ["SIGINT", "SIGTERM"])
def test_a_stop_during_the_compile_comes_at_once_not_after_it(monkeypatch, stop_signal):
    """A Ctrl-C or SIGTERM while the programs compile had waited for the compile to end (a minute
    of the default config on this CPU) before train.py said it stopped; the compile is left running,
    noted, so that train.py does not wait for its threads at exit either."""
    import signal
    import threading
    import time

    from cmsac_jax import interrupts
    from cmsac_jax.runner import compile_programs

    monkeypatch.setattr(interrupts, "_requested", [])
    monkeypatch.setattr(interrupts, "_left_running", [])
    program = _Blocking()
    outer = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal (see the held_interrupt test)
    interrupts.stop_on_sigterm()

    def stop():  # once the compile is under way, as a user's Ctrl-C or a scheduler's SIGTERM comes
        if program.started.wait(20):
            os.kill(os.getpid(), getattr(signal, stop_signal))

    sender = threading.Thread(target=stop)
    t = time.perf_counter()
    sender.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            compile_programs({"chunk": (program, ())})
        assert time.perf_counter() - t < 15, "stopped while the compile went on"
        assert interrupts._left_running == ["compiling"] and not program.release.is_set()
    finally:
        program.release.set()
        sender.join()
        for s, handler in outer.items():
            signal.signal(s, handler)


def test_a_script_stopped_during_a_compile_exits_at_once(tmp_path):
    """`interrupts.exit` after `left_running`: the work's threads are not waited for."""
    import subprocess
    import sys
    import time

    script = tmp_path / "stopped.py"
    script.write_text("import threading, time\n"
                      "from cmsac_jax import interrupts\n"
                      "threading.Thread(target=time.sleep, args=(60,)).start()  # not a daemon: Python waits\n"
                      "interrupts.left_running('compiling')\n"
                      "print('stopped', flush=False)\n"
                      "interrupts.exit(130)\n")
    t = time.perf_counter()
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=ROOT, timeout=50)
    assert (proc.returncode, proc.stdout) == (130, "stopped\n") and time.perf_counter() - t < 30


def test_a_sigterm_stops_a_run_as_ctrl_c_does_and_names_the_resume(tmp_path):
    """`timeout`, `kill` and a scheduler's preemption send SIGTERM, whose Python default ended
    train.py at once, printing nothing: now the run stops before its next chunk, as a Ctrl-C, the
    saves end, the resume is named and the status is 143. Compiled programs come from the smoke
    run's (the suite's compile cache)."""
    out = tmp_path / "run"
    proc = run_cli("train.py", "--config", "configs/smoke.yaml", "--out", str(out), "--no-progress",
                   env={KILL_AT_ENV_VAR: "400:TERM"})
    assert proc.returncode == 143, proc.stderr
    assert proc.stderr.rstrip().endswith(
        f"stopped (SIGTERM); python train.py --out {out} --resume goes on from its latest checkpoint")
    assert "Traceback" not in proc.stderr, proc.stderr
    assert read_metrics(str(out / "metrics.jsonl"))[-1]["env_steps"] == 400
    assert "400" in os.listdir(out / "checkpoints") and not (out / "summary.json").exists()


def test_a_ctrl_c_names_the_resume_and_finds_a_sweeps_program_checkpoints(tmp_path):
    import train

    out = tmp_path / "sweep"
    assert train.stopped_note(str(out)) == "stopped (Ctrl-C) before the run folder was written"
    assert train.stopped_note(str(out), "SIGTERM") == "stopped (SIGTERM) before the run folder was written"
    (out / "program-cmsac" / "checkpoints").mkdir(parents=True)
    (out / "config.yaml").write_text("")
    start = train.stopped_note(str(out))
    assert f"python train.py --out {out} --resume" in start and "the start (no checkpoint was saved yet)" in start
    # a sweep with an algo.name axis saves each program's state under program-<algo>/checkpoints
    (out / "program-cmsac" / "checkpoints" / "400").mkdir()
    assert train.stopped_note(str(out)).endswith("goes on from its latest checkpoint")


def test_orbax_tracebacks_of_a_ctrl_c_are_not_logged():
    import logging
    import sys

    from cmsac_jax import checkpoint

    noise = checkpoint._OrbaxNoise()
    try:
        raise KeyboardInterrupt
    except KeyboardInterrupt:
        cut = logging.LogRecord("absl", logging.ERROR, __file__, 1, "Save Finalize thread failed.", (), sys.exc_info())
    kept = logging.LogRecord("absl", logging.ERROR, __file__, 1, "a save failed: disk full", (), None)
    assert not noise.filter(cut) and noise.filter(kept)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--set", "train.num_envs=lots"], "train.num_envs: expected an integer"),
        (["--set", "algo.name=ppo"], "algo.name: 'ppo' is not allowed; choose one of 'cmsac', 'msac'"),
        (["--set", "env.trajectory=circle"], "env.trajectory: 'circle' is not a trajectory; choose one of"),
        (["--set", "env.params.force_scal=5"], "env.params.force_scal: unknown key"),
        (["--set", "sweep.algo.hidden_sizes=[[8],[16]]"], "sweep.algo.hidden_sizes: cannot be swept"),
        (["--config", "configs/nope.yaml"], "does not exist"),
        (["--config", "configs"], "config file configs is a folder; name a YAML file in it"),
        (["--out", "README.md/run"], "README.md is a file, so no folder can be made under it"),
        (["--set", "algo.name=msac", "--set", "algo.msac_weights=[1]"],
         "algo.msac_weights: [1.0] has 1 weights but tray_balance has 2 phases (lift, target)"),
        (["--set", "algo.name=msac", "--set", "sweep.algo.msac_weights=[[0.9,0.1],[1]]"],
         "sweep.algo.msac_weights: [1.0] has 1 weights"),
        (["--set", "env.params.msac_target_weight=0.5"],
         "env.params.msac_target_weight: weighs only the env's own r_msac"),
        (["--resume"], "does not exist; drop --resume to start a new run there"),
        pytest.param(["--set", "algo.matmul_precision=bfloat16"], "algo.matmul_precision: 'bfloat16' needs a GPU",
                     marks=pytest.mark.skipif(jax.default_backend() != "cpu", reason="the refusal is CPU-only")),
    ],
)
def test_bad_config_stops_before_compiling(args, message, tmp_path, capsys, monkeypatch):
    """train.py's main, in this process (the CLI's exit code 2 is checked in a process of its own
    above): the message, and no run folder."""
    import train

    monkeypatch.setenv("XLA_FLAGS", os.environ.get("XLA_FLAGS", ""))  # main sets it for its children
    monkeypatch.setattr("cmsac_jax.interrupts.stop_on_sigterm", lambda: None)  # pytest's SIGTERM stays its own
    monkeypatch.chdir(ROOT)  # the paths are the repo's, as for run_cli
    out = tmp_path / "never"
    assert train.main(["--out", str(out), *args, "--no-progress"]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("inside", ["checkpoints/new", "best", "deeper/still/new", "LINK/new", "LINK/../new",
                                    "program-msac/new"])
def test_a_new_run_inside_another_runs_folder_is_refused(inside, tmp_path, capsys, monkeypatch):
    """Among a run's checkpoints/ (or best/, or beside its files, or a sweep's programs) a new run
    would be taken for one of them, or pruned with them: refused before anything is made, naming
    the run, also where a link leads there (LINK: to the run's checkpoints/; LINK/..: the run)."""
    import train

    monkeypatch.setenv("XLA_FLAGS", os.environ.get("XLA_FLAGS", ""))
    monkeypatch.setattr("cmsac_jax.interrupts.stop_on_sigterm", lambda: None)
    monkeypatch.chdir(ROOT)
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    shutil.copy(os.path.join(ROOT, "configs", "smoke.yaml"), run / "config.yaml")
    if inside.startswith("program-"):  # a sweep of several programs: its root has no checkpoints/ of its own
        (run / "checkpoints").rmdir()
        (run / "program-msac").mkdir()
    (tmp_path / "LINK").symlink_to(run / "checkpoints", target_is_directory=True)
    before = sorted(os.listdir(run))
    out = run / inside if not inside.startswith("LINK") else tmp_path / inside
    assert train.main(["--config", "configs/smoke.yaml", "--out", str(out), "--no-progress"]) == 2
    assert f"--out {out} lies inside the run folder {run}," in capsys.readouterr().err
    assert not os.path.exists(out) and sorted(os.listdir(run)) == before


def test_a_folder_of_runs_or_another_tools_may_hold_runs(tmp_path):
    from cmsac_jax.run_dir import check_outside_runs

    project = tmp_path / "project"  # another tool's config.yaml and checkpoints/
    (project / "checkpoints").mkdir(parents=True)
    (project / "config.yaml").write_text("model: resnet\nepochs: 3\n")
    check_outside_runs(str(project / "runs" / "a"))
    inputs = tmp_path / "experiment"  # this project's input config, kept beside the runs trained with it
    inputs.mkdir()
    shutil.copy(os.path.join(ROOT, "configs", "smoke.yaml"), inputs / "config.yaml")
    (inputs / "seed-0").mkdir()
    check_outside_runs(str(inputs / "seed-1"))


@pytest.mark.parametrize("paths, message", [
    ("[square,circle]", "train.eval_trajectories: 'circle' is not a trajectory; choose from"),
    ("[square,ellipse]", "train.eval_trajectories: 'ellipse' is the training path, evaluated as eval/... already"),
    ("[square,square]", "train.eval_trajectories: ['square', 'square'] names a path twice"),
])
def test_eval_trajectories_are_checked_with_the_config(paths, message):
    import train
    from cmsac_jax.config import ConfigError

    args = train.parse_args(["--config", "configs/smoke.yaml", "--set", f"train.eval_trajectories={paths}"])
    with pytest.raises(ConfigError) as e:
        train.load_config(args)
    assert message in str(e.value)
