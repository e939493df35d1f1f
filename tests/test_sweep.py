"""Sweeps: every grid point in one vmapped program, equal to the same run trained alone."""

import json
import os
import re

import jax
import numpy as np
import pytest

from cmsac_jax import config as config_lib
from cmsac_jax.checkpoint import Checkpointer
from cmsac_jax.config import ConfigError
from cmsac_jax.run_dir import RunError
from cmsac_jax.runner import train_run
from cmsac_jax.sweep import find_seed_axis, over_seeds, plan_memory, sweep_markdown, train_sweep
from cmsac_jax.sweep_grid import check_sweep, grid
from cmsac_jax.toy import ToyLiftTilt
from cmsac_jax.training import Hyperparams, make_trainer

TINY = [
    "algo.hidden_sizes=[16,16]", "algo.batch_size=32", "algo.num_init_states=8",
    "train.num_envs=8", "train.total_env_steps=640", "train.learning_starts=64", "train.buffer_capacity=1024",
    "train.chunk_iterations=20", "train.eval_every=320", "train.eval_episodes=4", "train.checkpoint_every=320",
    "train.seed=5",
]
LRS = [1e-4, 3e-4, 1e-3]


@pytest.fixture(scope="module")
def sweep_result(tmp_path_factory):
    cfg = config_lib.load(None, TINY + [f"sweep.algo.actor_lr={LRS}"])
    out = tmp_path_factory.mktemp("sweep") / "lr"
    return cfg, out, train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config,
                                 progress=False, plot=False)


def test_grid_combines_axes():
    cfg = config_lib.load(None, TINY + ["sweep.seed=[0,1]", "sweep.algo.tau=[0.01,0.02,0.03]"])
    points = grid(cfg)
    assert len(points) == 6
    assert [p[1].train.seed for p in points] == [0, 0, 0, 1, 1, 1]
    assert points[4][1].algo.tau == 0.02 and points[4][1].sweep.axes == {}


def test_each_sweep_run_matches_the_run_trained_alone(sweep_result, tmp_path):
    cfg, out, result = sweep_result
    for i, lr in enumerate(LRS):
        alone_cfg = config_lib.load(None, TINY + [f"algo.actor_lr={lr}"])
        alone = train_run(alone_cfg, ToyLiftTilt(), str(tmp_path / f"alone{i}"), make_trainer,
                          Hyperparams.from_config, progress=False, plot=False)
        trainer = make_trainer(alone_cfg, ToyLiftTilt())
        got = trainer.actor_params(jax.tree.map(lambda x: x[i], result.state))
        want = trainer.actor_params(alone.state)
        for a, b in zip(jax.tree.leaves(got), jax.tree.leaves(want)):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-4, atol=1e-5)
    a0 = jax.tree.leaves(trainer.actor_params(jax.tree.map(lambda x: x[0], result.state)))
    a2 = jax.tree.leaves(trainer.actor_params(jax.tree.map(lambda x: x[2], result.state)))
    assert any(not np.allclose(x, y) for x, y in zip(a0, a2)), "different learning rates must train differently"


def test_sweep_writes_one_run_folder_and_entry_per_run(sweep_result):
    cfg, out, result = sweep_result
    summary = json.loads((out / "sweep.json").read_text())
    assert summary["num_runs"] == 3 and len(summary["runs"]) == 3
    assert sorted(e["settings"]["algo.actor_lr"] for e in summary["runs"]) == sorted(LRS)
    key = summary["sorted_by"]
    scores = [e["final"][key] for e in summary["runs"]]
    assert scores == sorted(scores, reverse=True), "best first"
    for i in range(3):
        run = out / f"run-{i:03d}"
        assert (run / "metrics.jsonl").is_file() and (run / "config.yaml").is_file()
        assert config_lib.load(str(run / "config.yaml")).algo.actor_lr == LRS[i]
    assert (out / "sweep.md").read_text().startswith("# Sweep: 3 runs")
    assert "over_seeds" not in summary, "no seed axis: nothing to group over seeds"


def test_each_sweep_run_keeps_its_own_best_actor(sweep_result):
    """Each run's best evaluation (by the sweep's ranking key) and that step's actor of its own."""
    cfg, out, result = sweep_result
    abstract = jax.eval_shape(lambda s: make_trainer(cfg, ToyLiftTilt()).actor_params(s),
                              jax.tree.map(lambda x: jax.ShapeDtypeStruct(x.shape[1:], x.dtype), result.state))
    actors = []
    for i, run in enumerate(result.runs):
        key = json.loads((out / "sweep.json").read_text())["sorted_by"]
        evaluated = [r for r in run.rows if r["env_steps"] > 0 and r["eval/env_steps"] == r["env_steps"]]
        top = max(evaluated, key=lambda r: r[key])
        assert json.loads((out / f"run-{i:03d}" / "summary.json").read_text())["best"] == \
            {"env_steps": top["env_steps"], "metric": key, "value": top[key], "since_env_steps": 0}
        best = Checkpointer(str(out / f"run-{i:03d}" / "best"), read_only=True)
        full = Checkpointer(str(out / f"run-{i:03d}" / "checkpoints"), read_only=True)
        assert best.steps() == [top["env_steps"]]
        got, want = best.restore_actor(top["env_steps"], abstract)[0], full.restore_actor(top["env_steps"], abstract)[0]
        best.close(), full.close()
        for a, b in zip(jax.tree.leaves(got), jax.tree.leaves(want)):
            np.testing.assert_array_equal(a, b)
        actors.append(got)
    assert any(not np.array_equal(a, b) for a, b in zip(*map(jax.tree.leaves, actors[:2]))), "each run its own"


def test_cmsac_and_msac_in_one_sweep_run_as_one_program_each(tmp_path):
    cfg = config_lib.load(None, TINY + ["sweep.algo.name=[cmsac,msac]", "sweep.seed=[0,1]"])
    out = tmp_path / "algos"
    result = train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, progress=False)
    summary = json.loads((out / "sweep.json").read_text())
    assert summary["num_runs"] == 4 and summary["programs"] == 2
    assert (out / "learning_curves.png").stat().st_size > 10_000, "every run's curves in one figure"
    assert sorted((e["settings"]["algo.name"], e["settings"]["seed"]) for e in summary["runs"]) == [
        ("cmsac", 0), ("cmsac", 1), ("msac", 0), ("msac", 1)]
    assert (out / "program-cmsac" / "checkpoints").is_dir() and (out / "program-msac" / "checkpoints").is_dir()
    assert config_lib.load(str(out / "run-002" / "config.yaml")).algo.name == "msac"
    assert "J/phase1" in result.runs[0].rows[-1] and "J/phase1" not in result.runs[2].rows[-1]
    # one group per algorithm over its two seeds, its mean that of its runs' final values
    groups = {g["settings"]["algo.name"]: g for g in summary["over_seeds"]}
    finals = {e["run"]: e["final"] for e in summary["runs"]}
    assert groups["cmsac"]["runs"] == ["run-000", "run-001"] and groups["msac"]["seeds"] == [0, 1]
    key = summary["sorted_by"]
    want = np.mean([finals["run-002"][key], finals["run-003"][key]])
    assert groups["msac"]["mean"][key] == pytest.approx(want)
    assert "## Over seeds" in (out / "sweep.md").read_text()
    # resumed at its length with a key a resume may change: neither program trains, and no file
    # (the sweep's own config.yaml included) is written again
    files = {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in sorted(out.rglob("*"))
             if p.is_file() and "checkpoints" not in p.parts}
    again = config_lib.load(None, TINY + ["sweep.algo.name=[cmsac,msac]", "sweep.seed=[0,1]", "train.eval_episodes=2"])
    train_sweep(again, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True, progress=False)
    assert {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in files} == files, "a file was written again"


def test_a_sweeps_figure_draws_each_group_over_seeds_as_one(tmp_path, saved_figures):
    from cmsac_jax.runner import Run
    from cmsac_jax.sweep import plot_sweep

    figures = saved_figures
    cfg = config_lib.load(None, TINY)
    rows = lambda k: [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": k * s} for s in (1, 2)]
    runs = [Run(str(tmp_path / f"run-00{i}"), cfg, rows(i + 1)) for i in range(4)]
    summary = {"over_seeds": [{"settings": {"algo.tau": 0.01}, "seeds": [0, 1], "runs": ["run-000", "run-001"]},
                              {"settings": {"algo.tau": 0.02}, "seeds": [0, 1], "runs": ["run-002", "run-003"]}]}
    plot_sweep(summary, runs, str(tmp_path / "c.png"), ("lift",))
    panel = figures[0].axes[0]
    assert [t.get_text() for t in panel.get_legend().get_texts()] == [
        "algo.tau=0.01 (2 seeds)", "algo.tau=0.02 (2 seeds)", "phase 0 (lift)"]
    assert len([line for line in panel.lines if len(line.get_xdata())]) == 4
    plot_sweep({}, runs[:2], str(tmp_path / "d.png"))  # no seed axis: each run as itself
    assert [t.get_text() for t in figures[1].axes[0].get_legend().get_texts()] == ["run-000", "run-001", "phase 0"]


def test_every_program_of_a_sweep_is_weighed_before_any_trains_or_is_written(tmp_path, monkeypatch):
    """A second program that cannot fit is refused before the first trains: no folder is left
    that would block the same command with a fix (a smaller buffer) next time."""
    from cmsac_jax import sweep as sweep_lib
    from cmsac_jax.runner import abstract_state
    from cmsac_jax.sweep_grid import programs

    cfg = config_lib.load(None, TINY + ["sweep.algo.name=[msac,cmsac]", "sweep.seed=[0,1]"])
    points = grid(cfg)
    need = {base.algo.name: sweep_lib.HEADROOM * sum(sweep_lib.memory_terms(abstract_state(
        base, [points[i][1] for i in idx], ToyLiftTilt(), make_trainer, Hyperparams.from_config)).values())
        for _, idx, base in programs(cfg, points)}
    assert need["msac"] < need["cmsac"], need  # MSAC's one critic set per agent against C-MSAC's one per phase
    monkeypatch.setattr(sweep_lib, "device_memory_bytes", lambda: int(need["msac"] + need["cmsac"]) // 2)
    out = tmp_path / "algos"
    with pytest.raises(ConfigError, match="of device memory but"):
        train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, progress=False, plot=False)
    assert not out.exists()


@pytest.mark.parametrize("override, message", [
    ("algo.matmul_precision=bfloat16", "algo.matmul_precision: 'bfloat16' needs a GPU"),
    ("train.devices=2", "train.devices: 2 asked for but only 1 device"),
])
def test_a_sweep_of_several_programs_refuses_its_backend_and_devices_before_its_folder(tmp_path, override, message):
    """With an algo.name axis the sweep writes its own config.yaml before the first program trains:
    a setting the machine cannot run is refused before that, so the same command with the fix runs."""
    if jax.default_backend() != "cpu" or jax.device_count() != 1:
        pytest.skip("the refusals are those of a machine with one CPU device")
    cfg = config_lib.load(None, TINY + ["sweep.algo.name=[cmsac,msac]", "sweep.seed=[0,1]", override])
    out = tmp_path / "algos"
    with pytest.raises(ConfigError, match=message):
        train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, progress=False, plot=False)
    assert not out.exists()


def test_over_seeds_groups_runs_that_differ_only_in_their_seed():
    rows = [("cmsac", 0.1, 0, 0.9), ("cmsac", 0.1, 1, 0.7), ("msac", 0.1, 0, 0.5), ("msac", 0.1, 1, 0.6),
            ("cmsac", 0.2, 0, 0.95), ("cmsac", 0.2, 1, None)]
    entries = [{"run": f"run-{i:03d}", "settings": {"algo.name": a, "algo.tau": t, "train.seed": sd},
                "final": {} if v is None else {"eval/target_reward": v}} for i, (a, t, sd, v) in enumerate(rows)]
    axes = {"algo.name": ["cmsac", "msac"], "algo.tau": [0.1, 0.2], "train.seed": [0, 1]}
    assert find_seed_axis(axes) == "train.seed" and find_seed_axis({"seed": [0]}) == "seed"
    assert find_seed_axis({"algo.tau": [0.1]}) is None
    groups = over_seeds(entries, "train.seed", ["algo.name", "algo.tau"], "eval/target_reward")
    assert [(g["settings"]["algo.name"], g["settings"]["algo.tau"]) for g in groups] == [
        ("cmsac", 0.2), ("cmsac", 0.1), ("msac", 0.1)], "best mean first"
    # a run without a final value is left out of its group's statistics, not counted as zero
    assert groups[0]["mean"]["eval/target_reward"] == 0.95 and groups[0]["runs"] == ["run-004", "run-005"]
    assert groups[0]["n"]["eval/target_reward"] == 1 and groups[0]["std"]["eval/target_reward"] is None
    assert groups[1]["mean"]["eval/target_reward"] == pytest.approx(0.8)
    assert groups[1]["std"]["eval/target_reward"] == pytest.approx(np.std([0.9, 0.7], ddof=1))
    summary = {"num_runs": 6, "axes": axes, "sorted_by": "eval/target_reward", "runs": entries, "over_seeds": groups}
    table = sweep_markdown(summary).split("## Over seeds")[1]
    assert "| cmsac | 0.1 | 0, 1 | 0.8 ± 0.14 |" in table and "| cmsac | 0.2 | 0, 1 | 0.95 (1 seed) |" in table


def test_sweep_table_puts_the_ranking_key_on_each_other_path_beside_it():
    """train.eval_trajectories: the runs' eval/<path>/target_reward follow eval/target_reward; the
    paths' other numbers stay out of the table (they are in sweep.json)."""
    final = {"eval/target_reward": 0.5, "eval/square/target_reward": 0.4, "eval/triangle/target_reward": 0.3,
             "eval/square/lift_reward": 0.2, "eval/lift_reward": 0.9, "J/phase0": 80.0}
    summary = {"num_runs": 1, "axes": {"seed": [0]}, "sorted_by": "eval/target_reward",
               "runs": [{"run": "run-000", "settings": {"seed": 0}, "final": final}]}
    header = sweep_markdown(summary).splitlines()[2]
    assert header == ("| run | seed | eval/target_reward | eval/square/target_reward | eval/triangle/target_reward | "
                      "eval/lift_reward | J/phase0 |")


def test_over_seeds_takes_list_valued_axes():
    weights = [[0.85, 0.15], [0.5, 0.5]]
    entries = [{"run": f"run-{i:03d}", "settings": {"algo.msac_weights": w, "seed": sd},
                "final": {"eval/target_reward": 0.1 * i}} for i, (w, sd) in enumerate((w, sd) for w in weights for sd in (0, 1))]
    groups = over_seeds(entries, "seed", ["algo.msac_weights"], "eval/target_reward")
    assert [g["settings"]["algo.msac_weights"] for g in groups] == [weights[1], weights[0]]
    assert groups[0]["runs"] == ["run-002", "run-003"] and groups[0]["mean"]["eval/target_reward"] == pytest.approx(0.25)


@pytest.mark.parametrize("key", ["algo.hidden_sizes", "train.num_envs", "train.updates_per_step",
                                 "algo.critic_update", "env.params.force_scale"])
def test_sweep_over_a_shape_changing_key_is_refused(key):
    cfg = config_lib.load(None, [f"sweep.{key}=[1,2]"])
    with pytest.raises(ConfigError, match=f"sweep.{key}: cannot be swept") as e:
        check_sweep(cfg)
    assert "Sweepable keys are: seed, algo.actor_lr" in str(e.value) and "and algo.name" in str(e.value)


@pytest.mark.parametrize("override, message", [
    ("sweep.algo.actor_lr=[1e-3,fast]", "sweep.algo.actor_lr[1]: expected a number, got 'fast'"),
    ("sweep.seed=[0,1.5]", "sweep.seed[1]: expected an integer, got 1.5"),
    ("sweep.algo.name=[cmsac,ppo]", "sweep.algo.name[1]: 'ppo' is not allowed; choose one of 'cmsac', 'msac'"),
    ("sweep.seed=[0,1,0]", "sweep.seed: 0 is listed twice; list each value once"),
    ("sweep.algo.actor_lr=[1e-3,0.001]", "sweep.algo.actor_lr: 0.001 is listed twice"),
    ("sweep.algo.msac_weights=[[0.5,0.5],[0.5,0.5]]", "sweep.algo.msac_weights: (0.5, 0.5) is listed twice"),
    ("sweep.seed=[]", "sweep.seed: expected a non-empty list of values, got []"),  # as the user wrote it, not ()
])
def test_sweep_value_of_the_wrong_type_or_listed_twice_is_named(override, message):
    cfg = config_lib.load(None, [override])
    with pytest.raises(ConfigError) as e:
        check_sweep(cfg)
    assert message in str(e.value)


def test_sweep_value_out_of_range_is_named_as_the_axis_value():
    cfg = config_lib.load(None, ["sweep.algo.actor_lr=[1e-3,-1]"])
    with pytest.raises(ConfigError, match=re.escape("sweep.algo.actor_lr[1] = -1.0: algo.actor_lr: must be a finite "
                                                    "number > 0, got -1.0")):
        grid(cfg)


def test_memory_plan_refuses_what_cannot_fit_and_names_the_biggest_term():
    cfg = config_lib.load(None, TINY)
    trainer = make_trainer(cfg, ToyLiftTilt())
    abstract = jax.eval_shape(trainer.init, jax.random.PRNGKey(0), Hyperparams.from_config(cfg.algo))
    lines = []
    plan_memory(abstract, 1, available=2**40, log=lines.append)
    assert lines and "memory plan" in lines[0]
    with pytest.raises(ConfigError, match="biggest term is replay"):
        plan_memory(abstract, 1, available=2**10, log=lines.append)


def test_sweep_resume_continues_the_whole_sweep(sweep_result, tmp_path):
    """Half the steps, then --resume to the full length: the same runs as the unbroken sweep."""
    cfg_full, _, full = sweep_result
    out = tmp_path / "resumed"
    half = config_lib.load(None, TINY + [f"sweep.algo.actor_lr={LRS}", "train.total_env_steps=320"])
    train_sweep(half, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, progress=False, plot=False)
    before = {p: p.read_bytes() for p in sorted(out.rglob("*.*")) if p.suffix in (".yaml", ".json", ".jsonl")}
    other_axis = config_lib.load(None, TINY + ["sweep.algo.actor_lr=[0.001,0.005]", "train.total_env_steps=640"])
    with pytest.raises(RunError, match=r"sweep\.algo\.actor_lr is \[0\.001, 0\.005\] here but"):
        train_sweep(other_axis, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True,
                    progress=False, plot=False)
    assert {p: p.read_bytes() for p in before} == before  # refused before anything was written
    resumed = train_sweep(cfg_full, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True,
                          progress=False, plot=False)
    for a, b in zip(jax.tree.leaves(resumed.state), jax.tree.leaves(full.state)):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    rows = [json.loads(line) for line in (out / "run-001" / "metrics.jsonl").read_text().splitlines()]
    assert [r["env_steps"] for r in rows] == [0, 160, 320, 480, 640]


def test_a_resumed_sweep_keeps_each_runs_best_as_of_its_checkpoint(tmp_path, monkeypatch):
    """Stopped (Ctrl-C) after env step 480's evaluation and best saves but before a checkpoint
    (320 is the last), then resumed: a best saved at 480 is moved aside, the best as of 320 is
    the one to beat, and each run ends with the best of its own metrics."""
    from cmsac_jax import runner

    cfg = config_lib.load(None, TINY + [f"sweep.algo.actor_lr={LRS}", "train.eval_every=160"])
    out = tmp_path / "stopped"
    update, calls = runner._Progress.update, []

    def stop_after_480(self, n, postfix):
        update(self, n, postfix)
        calls.append(n)
        if len(calls) == 3:  # chunks end at 160, 320, 480 env steps
            raise KeyboardInterrupt

    monkeypatch.setattr(runner._Progress, "update", stop_after_480)
    with pytest.raises(KeyboardInterrupt):
        train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, progress=False, plot=False)
    monkeypatch.undo()
    at_stop = [sorted(int(p.name) for p in (out / f"run-{i:03d}" / "best").iterdir() if p.name.isdigit())
               for i in range(len(LRS))]
    assert any(steps[-1] == 480 for steps in at_stop), f"no run's best came after its checkpoint: {at_stop}"
    train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True, progress=False,
                plot=False)
    for i, steps in enumerate(at_stop):
        run = out / f"run-{i:03d}"
        rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
        evaluated = [r for r in rows if r["env_steps"] > 0 and r["eval/env_steps"] == r["env_steps"]]
        top = max(evaluated, key=lambda r: r["eval/return_phase1"])
        assert json.loads((run / "summary.json").read_text())["best"] == {
            "env_steps": top["env_steps"], "metric": "eval/return_phase1", "value": top["eval/return_phase1"],
            "since_env_steps": 0}
        assert sorted(p.name for p in (run / "best").iterdir()) == [str(top["env_steps"])]
        aside = sorted(p.name.split("-")[0] for p in (run / "best.replaced").iterdir()) \
            if (run / "best.replaced").exists() else []
        assert aside == [str(s) for s in steps if s > 320], (steps, aside)


def test_a_sweep_killed_between_its_runs_checkpoints_and_its_own_resumes(sweep_result, tmp_path):
    """Killed after each run's actor checkpoint of 640 was on disk but before the sweep's own
    (orbax finishes them in any order): the resume goes on from 320, moves the runs' 640 aside
    (kept) and saves them again, ending as the unbroken sweep. A run's own 320 that never came
    to disk is saved from the sweep's."""
    import shutil

    cfg, done, full = sweep_result
    out = tmp_path / "killed"
    shutil.copytree(done, out)
    shutil.rmtree(out / "checkpoints" / "640")
    shutil.rmtree(out / "run-001" / "checkpoints" / "320")
    resumed = train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True,
                          progress=False, plot=False)
    for a, b in zip(jax.tree.leaves(resumed.state), jax.tree.leaves(full.state)):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    for i in range(len(LRS)):
        run = out / f"run-{i:03d}"
        assert Checkpointer(str(run / "checkpoints"), read_only=True).steps() == [320, 640]
        assert [p.name.split("-")[0] for p in (run / "checkpoints.replaced").iterdir()] == ["640"]


def test_a_resume_to_a_lowered_total_sets_aside_the_runs_steps_after_the_sweeps(sweep_result, tmp_path):
    """The sweep's last checkpoint is 320 (its 640 never came to disk) and the resume asks for 320
    steps in all: nothing trains, and each run's own 640, which no sweep checkpoint matches, is
    moved aside (kept) instead of being evaluated as the run's latest."""
    import shutil

    _, done, _ = sweep_result
    out = tmp_path / "lowered"
    shutil.copytree(done, out)
    shutil.rmtree(out / "checkpoints" / "640")
    shorter = config_lib.load(None, TINY + [f"sweep.algo.actor_lr={LRS}", "train.total_env_steps=320"])
    train_sweep(shorter, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True,
                progress=False, plot=False)
    for i in range(len(LRS)):
        run = out / f"run-{i:03d}"
        assert Checkpointer(str(run / "checkpoints"), read_only=True).steps() == [320]
        assert [p.name.split("-")[0] for p in (run / "checkpoints.replaced").iterdir()] == ["640"]
        assert all(int(p.name) <= 320 for p in (run / "best").iterdir())


def test_a_new_runs_folders_have_their_config_before_any_checkpoint_folder(tmp_path, monkeypatch):
    """A kill between the two would leave a folder that is neither empty nor a run: neither a new
    run nor --resume would take it."""
    from cmsac_jax import runner

    opened = []

    class Watched(Checkpointer):
        def __init__(self, directory, *args, **kwargs):
            run = os.path.dirname(os.path.normpath(directory))
            opened.append((run, os.path.isfile(os.path.join(run, "config.yaml"))))
            super().__init__(directory, *args, **kwargs)

    monkeypatch.setattr(runner, "Checkpointer", Watched)
    cfg = config_lib.load(None, TINY + ["sweep.seed=[0,1]", "train.total_env_steps=160"])
    train_sweep(cfg, ToyLiftTilt(), str(tmp_path / "new"), make_trainer, Hyperparams.from_config, progress=False,
                plot=False)
    assert len({run for run, _ in opened}) == 3 and all(has_config for _, has_config in opened), opened


def test_a_finished_sweeps_resume_does_what_a_kill_after_its_last_save_left_undone(sweep_result, tmp_path):
    """A kill after the sweep's last checkpoint, before a run's own actor checkpoint of that step
    and before orbax deleted the oldest steps and the best was pruned: the resume saves that
    actor from the sweep's checkpoint, keeps the run's own train.keep_checkpoints (not a --set of
    it) and one best, and trains nothing."""
    import shutil

    from cmsac_jax.runner import read_best

    cfg, done, full = sweep_result
    out = tmp_path / "finished"
    shutil.copytree(done, out)
    shutil.rmtree(out / "run-001" / "checkpoints" / "640")
    text = (out / "config.yaml").read_text()
    assert "keep_checkpoints: 3" in text
    (out / "config.yaml").write_text(text.replace("keep_checkpoints: 3", "keep_checkpoints: 1"))  # as it trained
    best = out / "run-002" / "best"
    (top,) = [p.name for p in best.iterdir()]
    shutil.copytree(best / top, best / "1")  # an older best, not yet pruned
    wanted = read_best(str(out / "run-002"))
    (out / "run-000" / "summary.json").write_text("")  # cut short by a kill, as before it was written whole
    more = config_lib.load(None, TINY + [f"sweep.algo.actor_lr={LRS}", "train.keep_checkpoints=5"])
    train_sweep(more, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True, progress=False,
                plot=False)
    for folder in [out, *(out / f"run-{i:03d}" for i in range(len(LRS)))]:
        assert Checkpointer(str(folder / "checkpoints"), read_only=True).steps() == [640], folder
    abstract = jax.tree.map(lambda x: jax.ShapeDtypeStruct(x.shape[1:], x.dtype), full.state)
    trainer = make_trainer(cfg, ToyLiftTilt())
    saved, _ = Checkpointer(str(out / "run-001" / "checkpoints"), read_only=True).restore_actor(
        640, trainer.actor_params(abstract))
    for a, b in zip(jax.tree.leaves(saved), jax.tree.leaves(trainer.actor_params(jax.tree.map(lambda x: x[1], full.state)))):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert sorted(p.name for p in best.iterdir()) == [top] and read_best(str(out / "run-002")) == wanted
    summary, before = (json.loads((f / "run-000" / "summary.json").read_text()) for f in (out, done))
    assert summary["best"] == before["best"] and summary["final"] == before["final"] and summary["compile_s"] is None


def test_sweep_resume_refuses_a_removed_run_folder_and_finishes_nothing_twice(sweep_result, tmp_path):
    import shutil

    cfg, done, _ = sweep_result
    out = tmp_path / "copy"
    shutil.copytree(done, out)
    files = {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in sorted(out.rglob("*"))
             if p.is_file() and "checkpoints" not in p.parts}
    resumed = train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True,
                          progress=False, plot=False)  # already at its length: nothing is compiled or rewritten
    assert resumed.summary["sweep"]["runs"] == json.loads((done / "sweep.json").read_text())["runs"]
    assert {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in files} == files, "a file was written again"
    shutil.rmtree(out / "run-001")
    with pytest.raises(RunError, match=r"run-001/metrics\.jsonl does not reach the checkpoint's env step 640 \(it is "
                                       r"missing or empty\).*cannot rebuild"):
        train_sweep(cfg, ToyLiftTilt(), str(out), make_trainer, Hyperparams.from_config, resume=True,
                    progress=False, plot=False)
    assert not (out / "run-001").exists()
