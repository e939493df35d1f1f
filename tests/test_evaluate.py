"""evaluate.py on a checkpoint of configs/smoke.yaml: outputs, exactness, metrics, bad input, video."""

import json
import os
import pathlib
import re
import shutil

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import yaml

import envs
import evaluate
from conftest import run_cli
from envs.controllers import hold_level

T = 50  # the smoke config's episode length


@pytest.fixture(scope="module")
def evaluated(smoke_run, tmp_path_factory):
    """The smoke run, a copy of it without its last checkpoint (another actor, the same config
    and folder name), and a sweep over two seeds made of the two, side by side."""
    run, _ = smoke_run
    earlier = tmp_path_factory.mktemp("earlier") / run.name
    shutil.copytree(run, earlier)
    last = max(int(p) for p in os.listdir(earlier / "checkpoints"))
    shutil.rmtree(earlier / "checkpoints" / str(last))
    # the folders train.py writes for `--set sweep.seed=[0,1]` (tests/test_sweep.py checks them)
    sweep = tmp_path_factory.mktemp("sweeps") / "seeds"
    for i, member in enumerate([run, earlier]):
        shutil.copytree(member, sweep / f"run-{i:03d}")
        cfg = yaml.safe_load((member / "config.yaml").read_text())
        cfg["train"]["seed"] = i
        (sweep / f"run-{i:03d}" / "config.yaml").write_text(yaml.safe_dump(cfg))
    cfg["sweep"] = {"axes": {"seed": [0, 1]}}
    (sweep / "config.yaml").write_text(yaml.safe_dump(cfg))
    out = tmp_path_factory.mktemp("eval") / "first"
    args = ["--run", str(run), "--run", str(earlier), "--run", str(sweep), "--trajectories", "ellipse,square",
            "--episodes", "6", "--disturbance", "0,10", "--video", "--video-size", "160x120", "--no-progress"]
    (out.parent / "args.json").write_text(json.dumps(args))
    proc = run_cli("evaluate.py", *args, "--out", str(out), check=True)
    return run, out, proc


def evaluated_args(out) -> list[str]:
    return json.loads((out.parent / "args.json").read_text())


def test_all_outputs_appear_with_their_keys(evaluated):
    run, out, proc = evaluated
    result = json.loads((out / "eval.json").read_text())
    assert len(result["runs"]) == 4, "two --run flags and a sweep of two runs, side by side"
    assert "read only" not in proc.stderr, "orbax's notice for every checkpoint opened to read"
    for entry in result["runs"].values():
        assert set(entry["trajectories"]) == {"ellipse", "square"}
        for t in entry["trajectories"].values():
            for key in ("target_reward_mean", "target_reward_std", "lift_reward_mean", "on_target_ratio_mean",
                        "episodes", "terminations"):
                assert key in t
            assert t["episodes"] == 6 and 0.0 <= t["target_reward_mean"] <= 1.0
        assert [e["magnitude"] for e in entry["robustness"]] == [0.0, 10.0]
        assert {"magnitude", "target_reward_mean", "target_reward_std"} <= set(entry["robustness"][0])
    names = list(result["runs"])
    earlier = evaluated_args(out)[3]
    assert names == [f"{run.parent.name}/{run.name}", f"{os.path.basename(os.path.dirname(earlier))}/{run.name}",
                     "seeds/run-000", "seeds/run-001"], \
        "runs of one folder name are told apart by their parent folders; a sweep's folder stands for its runs"
    first, second = result["runs"][names[0]], result["runs"][names[1]]
    assert second["step"] < first["step"]
    for name in names:  # the terminal says which step each run is evaluated at
        assert f"evaluating {name}: its checkpoint of env step {result['runs'][name]['step']:,}\n" in proc.stderr
    # one program for every trajectory and magnitude, shared by all runs, each on its own actor
    assert "1 evaluation program for 4 runs" in proc.stdout
    assert first["trajectories"]["ellipse"] != second["trajectories"]["ellipse"]
    assert result["runs"]["seeds/run-000"]["trajectories"] == first["trajectories"], "the same checkpoint"
    md = (out / "eval.md").read_text()
    assert "| square |" in md and "Robustness" in md
    assert f"\n6 episodes per path and per disturbance magnitude, from the same starts in each; evaluation seed " \
           f"{result['seed']}.\n" in md, "how many episodes each mean is over"
    for png in ("on_target_hist.png", "robustness.png", "learning_curves.png", "over_seeds.png"):
        assert (out / png).stat().st_size > 10_000, png
        assert (out / png).with_suffix(".pdf").read_bytes().startswith(b"%PDF"), png


def test_a_sweep_over_seeds_is_summarized_over_its_seeds(evaluated):
    _, out, _ = evaluated
    result = json.loads((out / "eval.json").read_text())
    (group,) = result["over_seeds"]  # one setting of the other axes (there are none)
    assert group["sweep"] == "seeds" and group["seeds"] == [0, 1] and group["settings"] == {}
    assert group["runs"] == ["seeds/run-000", "seeds/run-001"]
    # each of the sweep's runs carries its grid point, in eval.json and in eval.md's runs table
    assert [result["runs"][r].get("settings") for r in result["runs"]] == [None, None, {"seed": 0}, {"seed": 1}]
    rows = [line for line in (out / "eval.md").read_text().splitlines() if line.endswith(" |")][:5]  # no "---|"
    assert rows[0].endswith("| algo | sweep settings |")
    assert [r.rsplit("|", 2)[1].strip() for r in rows[1:]] == ["-", "-", "seed=0", "seed=1"]
    members = [result["runs"][r] for r in group["runs"]]
    for t in ("ellipse", "square"):
        values = [m["trajectories"][t]["target_reward_mean"] for m in members]
        np.testing.assert_allclose(group["mean"][f"{t}/target_reward"], np.mean(values), rtol=1e-12)
        np.testing.assert_allclose(group["std"][f"{t}/target_reward"], np.std(values, ddof=1), rtol=1e-12)
    kicked = [m["robustness"][1]["target_reward_mean"] for m in members]
    np.testing.assert_allclose(group["mean"]["disturbance 10.0/target_reward"], np.mean(kicked), rtol=1e-12)
    assert "## Over seeds" in (out / "eval.md").read_text()


def test_a_sweep_named_twice_keeps_its_runs_apart(evaluated, tmp_path):
    _, out, _ = evaluated
    sweep = [a for a in evaluated_args(out) if a.endswith("seeds")][0]
    runs, sweeps = evaluate.expand_runs([sweep, sweep])
    assert [n for n, _ in runs] == ["0-seeds/run-000", "1-seeds/run-001", "2-seeds/run-000", "3-seeds/run-001"]
    assert [[m["run"] for m in s["runs"]] for s in sweeps] == [[n for n, _ in runs[:2]], [n for n, _ in runs[2:]]]
    assert sweeps[0]["runs"][1]["settings"] == {"seed": 1}
    # two sweeps of one folder name are named as their runs are, so their groups over seeds stay apart
    other = tmp_path / "b" / "seeds"
    shutil.copytree(sweep, other)
    runs, sweeps = evaluate.expand_runs([sweep, str(other)])
    assert [s["sweep"] for s in sweeps] == [n.rsplit("/run-", 1)[0] for n, _ in runs[::2]]
    assert sweeps[1]["sweep"] == "b/seeds" and sweeps[0]["sweep"] != "b/seeds"
    # one of its runs on its own keeps the sweep's name, as in the whole sweep's evaluation
    alone = os.path.join(sweep, "run-001")
    assert [n for n, _ in evaluate.expand_runs([alone])[0]] == ["seeds/run-001"]
    assert evaluate.default_names([alone, "runs/run-001"]) == ["seeds-run-001", "run-001"]


def test_sweeps_that_differ_only_in_their_seeds_are_summarized_as_one_study(evaluated, tmp_path):
    """Seeds 0-1 trained in one call and 2-3 in the next: one group over the four seeds. A sweep
    that shares a seed with them, or differs in anything else, keeps its own group."""
    _, out, _ = evaluated
    sweep = [a for a in evaluated_args(out) if a.endswith("seeds")][0]

    def part(name, seeds, **train):
        folder = tmp_path / name
        shutil.copytree(sweep, folder)
        cfg = yaml.safe_load((folder / "config.yaml").read_text())
        cfg["sweep"]["axes"]["seed"] = seeds
        cfg["train"].update(train)
        (folder / "config.yaml").write_text(yaml.safe_dump(cfg))
        return str(folder)

    parts = [part("s0-1", [0, 1]), part("s2-3", [2, 3]), part("again", [1, 4]), part("longer", [5, 6], total_env_steps=3200)]
    runs, sweeps = evaluate.expand_runs(parts)
    studies = evaluate.studies(sweeps)
    assert [s["sweep"] for s in studies] == ["s0-1 + s2-3", "again", "longer"]
    assert studies[0]["axes"] == {"seed": [0, 1, 2, 3]} and len(studies[0]["runs"]) == 4
    assert [s["sweep"] for s in sweeps] == ["s0-1", "s2-3", "again", "longer"], "the sweeps themselves unchanged"
    # the group over the study's four seeds, from each run's own results (here: the fixture's two runs twice)
    result = json.loads((out / "eval.json").read_text())["runs"]
    results = {name: result[f"seeds/run-{i % 2:03d}"] for i, (name, _) in enumerate(runs)}
    (group,) = evaluate.evaluation_over_seeds(studies[0], results, ["ellipse", "square"])
    assert group["sweep"] == "s0-1 + s2-3" and group["seeds"] == [0, 1, 2, 3]
    assert group["runs"] == ["s0-1/run-000", "s0-1/run-001", "s2-3/run-000", "s2-3/run-001"]
    values = [results[r]["trajectories"]["square"]["target_reward_mean"] for r in group["runs"]]
    np.testing.assert_allclose(group["std"]["square/target_reward"], np.std(values, ddof=1), rtol=1e-12)
    assert evaluate.same_but_seeds(evaluate.read_run_config(parts[0])) is not None
    assert evaluate.same_but_seeds(evaluate.read_run_config(os.path.join(parts[0], "run-000"))) is None, "no seed axis"


def test_a_sweeps_program_folder_is_refused_with_the_sweep_to_evaluate(evaluated, tmp_path):
    _, out, _ = evaluated
    sweep = tmp_path / "algos"  # train.py's layout for an algo.name axis: program-* beside run-*
    shutil.copytree([a for a in evaluated_args(out) if a.endswith("seeds")][0], sweep)
    (sweep / "sweep.json").write_text("{}")
    (sweep / "program-cmsac").mkdir()
    shutil.copy(sweep / "config.yaml", sweep / "program-cmsac" / "config.yaml")
    with pytest.raises(evaluate.EvalError, match=re.escape(f"evaluate the sweep (--run {sweep})")):
        evaluate.expand_runs([str(sweep / "program-cmsac")])


def test_a_sweep_with_a_missing_run_is_refused_before_any_work(evaluated, tmp_path, capsys):
    _, out, _ = evaluated
    sweep = [a for a in evaluated_args(out) if a.endswith("seeds")][0]
    partial = tmp_path / "seeds"
    shutil.copytree(sweep, partial)
    shutil.rmtree(partial / "run-001")
    assert evaluate.main(["--run", str(partial), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "the sweep has no" in err and "--resume" in err, err
    assert not (tmp_path / "o").exists()


def test_a_sweep_given_with_one_of_its_runs_is_refused(evaluated, tmp_path, capsys):
    _, out, _ = evaluated
    sweep = [a for a in evaluated_args(out) if a.endswith("seeds")][0]
    run = os.path.join(sweep, "run-001")
    assert evaluate.main(["--run", sweep, "--run", run, "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    assert f"--run {run}: names the run {run}, which --run {sweep} names as well" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_video_has_one_frame_per_step_and_is_not_blank(evaluated):
    import imageio.v3 as iio

    _, out, proc = evaluated
    assert "os.fork()" not in proc.stderr, "ffmpeg started by forking the JAX process"
    videos = sorted(p for p in os.listdir(out) if p.endswith(".mp4"))
    assert len(videos) == 8, videos  # 4 runs x 2 trajectories
    result = json.loads((out / "eval.json").read_text())
    lengths = {f"{name.replace('/', '-')}-{t}.mp4": entry["trajectories"][t]["episode_lengths"][0]
               for name, entry in result["runs"].items() for t in entry["trajectories"]}
    assert sorted(lengths) == videos
    for video in videos[:2]:
        frames = iio.imread(out / video)
        # one frame per step of the episode shown (its first), not the frozen steps after it ended
        assert frames.shape == (lengths[video], 120, 160, 3), (video, frames.shape, lengths[video])
    assert 1 < lengths[videos[0]] <= T
    assert frames.std() > 10, "a blank video"
    # the caption in every frame: white letters at the top left, where the sky is black
    assert (frames[:, :8, :60].max(axis=(1, 2, 3)) > 150).all()
    assert not np.array_equal(frames[0], frames[-1]), "the scene moves"


def test_a_caption_names_the_run_and_gives_each_steps_rewards():
    lines = evaluate.caption_lines("seeds/run-000   square   env step 1,600", 49, 0.02,
                                   {"r_lift": np.float32(0.931), "r_target": np.float32(0.7), "on_target": np.float32(1)})
    assert lines == ["seeds/run-000   square   env step 1,600", "t  1.00 s   lift 0.93   target 0.70   on target"]
    off = evaluate.caption_lines("a", 0, 0.02, {"r_lift": 0.5, "r_target": 0.1, "on_target": 0.0})[1]
    assert "on target" not in off and len(off) == len(lines[1]), "monospaced: the box keeps its width"
    frame = np.full((480, 640, 3), 128, np.uint8)
    drawn = evaluate.draw_caption(frame, lines)
    assert drawn.shape == frame.shape and drawn.dtype == np.uint8
    changed = np.argwhere((drawn != frame).any(axis=-1))
    (top, left), (bottom, right) = changed.min(axis=0), changed.max(axis=0)
    assert top == 0 and left == 0 and bottom < 480 // 5 and right < 640 * 0.9, "a box at the top left"
    box = drawn[:bottom, :right]
    assert box.mean() < 100 and box.max() > 240, "white letters on a darkened box"
    # a small video: one short line that fits its width, in letters of at least 6 pixels
    step = {"r_lift": 0.931, "r_target": 0.7, "on_target": 1.0}
    short = evaluate.short_caption(49, 0.02, step)
    assert short == "1.00 s lift .93 target .70 on" and len(evaluate.short_caption(0, 0.02, step | {"on_target": 0})) \
        == len(short)
    small = np.full((120, 160, 3), 128, np.uint8)
    narrow = evaluate.draw_caption(small, lines, [short])
    changed = np.argwhere((narrow != small).any(axis=-1))
    assert changed.max(axis=0)[0] < 16 and changed.max(axis=0)[1] < 159, "one line, inside the frame"
    assert (evaluate.draw_caption(small, lines) != small).any(axis=-1)[:, -1].any(), "without it: cut at the edge"


def test_two_evaluations_agree_exactly(evaluated, tmp_path):
    run, out, _ = evaluated
    again = tmp_path / "again"
    run_cli("evaluate.py", *evaluated_args(out), "--out", str(again), check=True)  # loads the cached program
    first, second = (json.loads((d / "eval.json").read_text())["runs"] for d in (out, again))
    assert first == second


def test_a_runs_cells_are_its_paths_then_its_training_path_under_each_magnitude():
    cells = evaluate.evaluation_cells(["square", "ellipse"], [0.0, 10.0, 10.0], "ellipse")
    assert cells == [("square", 0.0), ("ellipse", 0.0), ("ellipse", 10.0)], "each cell once"
    assert evaluate.evaluation_cells(["square"], [0.0, 10.0], "ellipse") == [
        ("square", 0.0), ("ellipse", 0.0), ("ellipse", 10.0)]


def test_default_output_names_keep_runs_of_the_same_name_apart():
    assert evaluate.default_names(["runs/a", "runs/b"]) == ["a", "b"]
    assert evaluate.default_names(["runs/x/run-000", "runs/y/run-000", "runs/x/run-001"]) == [
        "x-run-000", "y-run-000", "run-001"]
    assert evaluate.default_names(["a/x/run-000", "b/x/run-000"]) == ["a-x-run-000", "b-x-run-000"]
    assert evaluate.default_names(["runs/a", "runs/a"]) == ["0-a", "1-a"]
    # '/' becomes '-': two labels that then read alike are told apart by position
    assert evaluate.default_names(["a-b/c", "z/c", "a/b-c", "y/b-c"]) == ["a-b-c", "z-c", "2-a-b-c", "y-b-c"]


def test_magnitudes_are_taken_once_each_from_the_smallest_up(tmp_path):
    (tmp_path / "config.yaml").write_text("")  # what validate_args looks for in a run folder
    args = evaluate.parse_args(["--run", str(tmp_path), "--disturbance", "20,0,10,0"])
    assert evaluate.validate_args(args)[1] == [0.0, 10.0, 20.0]


@pytest.fixture(scope="module")
def tray_env():
    return envs.make("tray_balance", trajectory="ellipse", episode_length=T)


@pytest.fixture(scope="module")
def scripted(tray_env):
    """A random policy, holding the tray level, and a policy gone to NaN (a diverged actor), 8 episodes
    at 0 and 40 N, in one program whose params pick the policy (a scripted policy needs none: one
    compile serves all three)."""
    hold = hold_level(tray_env)

    def policy(which, obs, key):
        random = jax.random.uniform(key, obs.shape[:-1] + (12,), minval=-1, maxval=1)
        return jnp.select([which == 0, which == 1], [random, hold(obs)], jnp.full_like(random, jnp.nan))

    # the undisturbed cell twice: every cell runs the same episodes
    run = evaluate.evaluation_program(tray_env, policy, 8, [("ellipse", 0.0), ("ellipse", 40.0), ("ellipse", 0.0)])
    return tuple(run(jnp.asarray(which)) for which in range(3))


def test_random_policy_scores_below_holding_the_tray_level(scripted):
    random, level, _ = (cells[0] for cells in scripted)  # no disturbance
    assert evaluate.summarize(level)["lift_reward_mean"] > 0.9
    assert evaluate.summarize(random)["lift_reward_mean"] < 0.3
    assert np.all(level["length"] == T), "holding the tray level survives the whole episode"


def test_disturbance_lowers_the_scripted_controllers_lift_reward(scripted):
    _, (calm, kicked, calm_again), _ = scripted
    assert calm["lift_reward"].shape == kicked["lift_reward"].shape == (8,)
    assert kicked["lift_reward"].mean() < calm["lift_reward"].mean()
    for key in calm:
        np.testing.assert_array_equal(calm_again[key], calm[key], err_msg=f"{key}: a cell's episodes differ")


def test_a_policy_gone_to_nan_ends_each_episode_as_nonfinite_and_scores_zero(scripted):
    """A diverged actor's NaN actions end its episodes at the first step (the nonfinite termination)
    with no reward, so eval.json's figures stay finite numbers, not NaN."""
    for cell in scripted[2]:
        s = evaluate.summarize(cell)
        assert s["terminations"]["nonfinite"] == s["episodes"] == 8
        assert s["episode_lengths"] == [1] * 8
        assert s["target_reward_mean"] == s["lift_reward_mean"] == s["on_target_ratio_mean"] == 0.0
        json.dumps(s, allow_nan=False)  # strict JSON: raises on a NaN or inf anywhere in the summary


@pytest.mark.parametrize(
    "args, message",
    [
        (["--run", "configs"], "not a run folder (no config.yaml)"),
        (["--run", "runs-that-are-not-there"], "--run runs-that-are-not-there: does not exist"),
        (["--run", "SMOKE", "--run", "SMOKE/"], "given twice; give each run (or sweep) once"),
        (["--trajectories", "ellipse,circle"], "--trajectories: unknown circle"),
        (["--trajectories", ""], "--trajectories: none given; choose from"),
        (["--episodes", "0"], "--episodes: must be > 0"),
        (["--disturbance", "0,-1"], "--disturbance: magnitudes must be finite numbers >= 0"),
        (["--disturbance", "nan,5"], "--disturbance: magnitudes must be finite numbers >= 0"),
        (["--disturbance", "inf"], "--disturbance: magnitudes must be finite numbers >= 0"),
        (["--disturbance", "a,b"], "--disturbance: cannot read"),
        (["--step", "7"], "--step 7: "),
        (["--video", "--video-size", "640"], "--video-size: cannot read '640'"),
        (["--video", "--video-size", "2000x100"], "multiples of 8, at most 1280x960"),
        (["--video-size", "320x240"], "--video-size sets the size of the videos that --video renders; add --video"),
        (["--video-plain"], "--video-plain renders the videos of --video without their captions; add --video"),
    ],
)
def test_bad_input_is_refused_with_its_message(smoke_run, tmp_path, capsys, args, message):
    run, _ = smoke_run
    args = [a.replace("SMOKE", str(run)) for a in args]
    base = [] if args[0] == "--run" else ["--run", str(run)]
    out = tmp_path / "never"
    assert evaluate.main([*base, *args, "--out", str(out), "--no-progress"]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_a_step_that_a_run_lacks_is_refused_for_every_run_before_jax_is_imported(smoke_run, tmp_path):
    run, _ = smoke_run
    proc = run_cli("-X", "importtime", "evaluate.py", "--run", str(run), "--step", "7", "--out", str(tmp_path / "o"))
    assert proc.returncode == 2
    assert f"--step 7: no checkpoint at that step in 1 of the 1 run(s): {run} has " in proc.stderr, proc.stderr
    imported = {line.rsplit("|", 1)[1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}
    assert "cmsac_jax.run_dir" in imported and not imported & {"jax", "mujoco", "brax", "orbax.checkpoint"}
    assert not (tmp_path / "o").exists()


def test_a_run_without_a_finished_checkpoint_is_refused_before_jax_is_imported(smoke_run, tmp_path):
    """A run that has just started (checkpoints/ still empty): refused at once, saying why."""
    run, _ = smoke_run
    started = tmp_path / "started"
    (started / "checkpoints").mkdir(parents=True)
    shutil.copy(run / "config.yaml", started / "config.yaml")
    (started / "metrics.jsonl").write_text("")
    proc = run_cli("-X", "importtime", "evaluate.py", "--run", str(run), "--run", str(started),
                   "--out", str(tmp_path / "o"))
    assert proc.returncode == 2
    assert f"no finished checkpoint yet in 1 of the 2 run(s): {started}. A run that is training" in proc.stderr
    imported = {line.rsplit("|", 1)[1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}
    assert not imported & {"jax", "mujoco", "brax", "orbax.checkpoint"}
    assert not (tmp_path / "o").exists()


def test_over_seeds_plot_has_no_empty_disturbance_panel_without_magnitudes(tmp_path):
    import imageio.v3 as iio

    group = {"sweep": "seeds", "settings": {"algo.name": "cmsac"}, "seeds": [0, 1],
             "mean": {"ellipse/target_reward": 0.5, "disturbance 10.0/target_reward": 0.4},
             "std": {"ellipse/target_reward": 0.1, "disturbance 10.0/target_reward": None}}
    widths = [iio.imread(evaluate.plot_over_seeds([group], ["ellipse"], mags, str(tmp_path / f"{len(mags)}.png"))).shape[1]
              for mags in ([], [10.0])]
    assert widths[1] > 1.8 * widths[0], widths  # bars alone, then bars and curves side by side


def test_the_best_checkpoint_is_evaluated_and_named(smoke_run, tmp_path, capsys):
    """`--step best`: each run's best actor while training, in <run>/eval-best, its table naming
    the evaluation that chose it."""
    run = tmp_path / "smoke"
    shutil.copytree(smoke_run[0], run)
    best = json.loads((run / "summary.json").read_text())["best"]
    assert evaluate.main(["--run", str(run), "--step", "best", "--trajectories", "ellipse", "--episodes", "2",
                          "--disturbance", "", "--no-progress"]) == 0
    entry = json.loads((run / "eval-best" / "eval.json").read_text())["runs"]["smoke"]
    assert entry["step"] == best["env_steps"] and entry["best"] == {"metric": best["metric"], "value": best["value"]}
    assert f"| smoke | {best['env_steps']} (best eval/target_reward in training: {best['value']:.3f}) |" in \
        (run / "eval-best" / "eval.md").read_text()
    without = tmp_path / "without"
    shutil.copytree(run, without)
    shutil.rmtree(without / "best")  # as train.keep_best=false leaves a run
    capsys.readouterr()
    assert evaluate.main(["--run", str(run), "--run", str(without), "--step", "best", "--out", str(tmp_path / "never"),
                          "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert f"--step best: {without} keeps no best checkpoint" in err and "leave --step out" in err, err
    assert not (tmp_path / "never").exists()


def test_an_interrupted_evaluation_leaves_no_folder_to_block_its_rerun(smoke_run, tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt  # Ctrl-C while the evaluation program is being built

    monkeypatch.setattr(evaluate, "evaluation_program", interrupted)
    out = tmp_path / "o"
    assert evaluate.main(["--run", str(smoke_run[0]), "--out", str(out), "--no-progress"]) == 130  # as a shell's Ctrl-C
    assert not out.exists()
    assert f"removed its incomplete {out}" in capsys.readouterr().err


@pytest.mark.parametrize("edit, message", [
    (lambda text: text.replace("batch_size:", "batchsize:"), "algo.batchsize: unknown key"),
    (lambda text: text + "algo: [\n", "while parsing"),
])
def test_a_run_config_edited_by_hand_is_named(smoke_run, tmp_path, capsys, edit, message):
    run = tmp_path / "edited"
    shutil.copytree(smoke_run[0], run)
    (run / "config.yaml").write_text(edit((run / "config.yaml").read_text()))
    assert evaluate.main(["--run", str(run), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert f"error: --run {run}: {run / 'config.yaml'} does not load (" in err and message in err, err
    assert "restore it as train.py wrote it" in err and "Traceback" not in err


def test_an_output_folder_under_a_file_is_refused_before_any_work(smoke_run, capsys):
    run, _ = smoke_run
    before = (run / "config.yaml").read_bytes()
    assert evaluate.main(["--run", str(run), "--out", str(run / "config.yaml" / "eval"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "config.yaml is a file, so no folder can be made under it; choose another folder with --out" in err, err
    assert (run / "config.yaml").read_bytes() == before


def test_existing_output_folder_is_never_overwritten(evaluated, capsys):
    run, out, _ = evaluated
    before = (out / "eval.json").read_text()
    assert evaluate.main(["--run", str(run), "--out", str(out), "--no-progress"]) == 2
    assert "never overwritten" in capsys.readouterr().err
    assert (out / "eval.json").read_text() == before


def test_an_evaluation_left_behind_by_a_resume_is_named_with_the_step_to_evaluate(evaluated, tmp_path, capsys):
    run, out, _ = evaluated
    earlier = pathlib.Path(evaluated_args(out)[3])  # the smoke run less its last checkpoint, evaluated in `out`
    grown = tmp_path / "grown"
    shutil.copytree(earlier, grown)
    result = json.loads((out / "eval.json").read_text())
    entry = next(e for e in result["runs"].values() if e["path"] == str(earlier))
    result["runs"] = {"grown": {**entry, "path": str(grown)}}  # its own evaluation, as evaluate.py wrote it
    (grown / "eval").mkdir()
    (grown / "eval" / "eval.json").write_text(json.dumps(result))
    last = max(int(p) for p in os.listdir(run / "checkpoints"))
    shutil.copytree(run / "checkpoints" / str(last), grown / "checkpoints" / str(last))  # then it trained on
    assert entry["step"] < last
    assert evaluate.main(["--run", str(grown), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert (f"{grown / 'eval'} already exists and is never overwritten: it holds the evaluation of {grown} at env "
            f"step {entry['step']:,} (its latest checkpoint is now env step {last:,})") in err, err
    assert f"evaluate the latest with --step {last} (it writes {grown / f'eval-{last}'})" in err, err
    assert json.loads((grown / "eval" / "eval.json").read_text()) == result
    assert not (grown / f"eval-{last}").exists()


def test_an_existing_evaluation_is_told_apart_by_the_steps_it_holds(tmp_path, monkeypatch):
    """The runs an existing eval.json holds, against each run's latest checkpoint: matched by path
    (as given then, from where evaluate.py ran then) or, in the runs' default folder, by name; a
    --step best evaluation's step is not the latest's; a sweep's runs at one latest step get --step."""
    def run(path, steps):
        for step in steps:
            (path / "checkpoints" / str(step)).mkdir(parents=True)
        return path

    def evaluation(out, entries):
        out.mkdir(parents=True)
        (out / "eval.json").write_text(json.dumps({"runs": entries}))
        return str(out)

    monkeypatch.chdir(tmp_path)
    r = run(tmp_path / "r", [400, 800])
    out = evaluation(r / "eval", {"r": {"path": "elsewhere/r", "step": 400}})  # evaluated from another folder
    message = evaluate.existing_output(out, [("r", "r")], None, ["r"])
    assert "holds the evaluation of r at env step 400 (its latest checkpoint is now env step 800)" in message, message
    assert f"--step 800 (it writes {os.path.join('r', 'eval-800')})" in message
    assert evaluate.existing_output(out, [("r", "r")], None, None).endswith("; choose another folder with --out"), \
        "a folder named by --out: only a run's own path tells that it is this run's evaluation"

    best = evaluation(tmp_path / "b", {"r": {"path": str(r), "step": 400, "best": {"metric": "m", "value": 1}}})
    assert evaluate.existing_output(best, [("r", str(r))], None, None).endswith("never overwritten; choose another "
                                                                               "folder with --out")

    sweep = tmp_path / "s"
    members = [("s/run-000", str(run(sweep / "run-000", [400, 800]))), ("s/run-001", str(run(sweep / "run-001", [800])))]
    out = evaluation(sweep / "eval", {name: {"path": path, "step": 400} for name, path in members})
    message = evaluate.existing_output(out, members, None, [str(sweep)])
    assert message.count("(its latest checkpoint is now env step 800)") == 2, message
    assert f"--step 800 (it writes {sweep / 'eval-800'})" in message


def test_a_checkpoint_that_does_not_match_its_config_is_refused(smoke_run, tmp_path, capsys):
    import shutil

    run = tmp_path / "edited"
    shutil.copytree(smoke_run[0], run)
    cfg = (run / "config.yaml").read_text().replace("- 32\n  - 32", "- 16\n  - 16")
    (run / "config.yaml").write_text(cfg)
    assert evaluate.main(["--run", str(run), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "does not match the shapes of its config.yaml" in err
    # told from the checkpoint's own actor signature, before orbax reads an array: the leaf and both shapes
    assert "its actor does not fit this config" in err and "checkpoint has float32[" in err, err


def test_the_variants_panel_names_the_path_each_run_was_trained_on(tmp_path, saved_figures):
    from cmsac_jax.runner import plot_learning_curves

    figures = saved_figures
    rows = [{"env_steps": s, "eval/return_phase1": 0.1 * s, "eval/square/return_phase1": 0.05 * s} for s in (1, 2)]
    plot_learning_curves({"a": rows, "b": rows}, str(tmp_path / "c.png"), ("lift", "target"),
                         trained_on={"a": "ellipse", "b": "circle"})
    legend = [t.get_text() for t in figures[0].axes[-1].get_legend().get_texts()]
    assert legend == ["a: ellipse (trained on)", "a: square", "b: circle (trained on)", "b: square"]
    # runs with no thresholds (MSAC): the constraint panels say so, with no axis of env steps they do not have
    for panel in figures[0].axes[1:3]:
        assert [t.get_text() for t in panel.texts] == ["no constraint phases (MSAC)"]
        assert not len(panel.get_xticks()) and not len(panel.get_yticks())


def test_a_sweeps_runs_are_drawn_as_their_group_beside_a_run_alone(tmp_path, saved_figures):
    from cmsac_jax.runner import plot_learning_curves

    figures = saved_figures
    entry = lambda ratio, reward: {"trajectories": {"ellipse": {"on_target_ratio": [ratio, ratio]}}, "trained_on": "ellipse",
                                   "robustness": [{"magnitude": 0.0, "target_reward_mean": reward, "target_reward_std": 0.1}]}
    runs = {"alone": entry(0.9, 0.9), "seeds/run-000": entry(0.2, 0.5), "seeds/run-001": entry(0.2, 0.7)}
    group = {"sweep": "seeds", "settings": {}, "seeds": [0, 1], "runs": ["seeds/run-000", "seeds/run-001"],
             "mean": {"ellipse/target_reward": 0.6, "disturbance 0.0/target_reward": 0.6},
             "std": {"ellipse/target_reward": 0.14, "disturbance 0.0/target_reward": 0.14}}
    result = {"runs": runs, "over_seeds": [group]}
    assert evaluate.run_groups(result) == {"alone": "alone", "seeds/run-000": "seeds (2 seeds)",
                                           "seeds/run-001": "seeds (2 seeds)"}
    assert evaluate.run_groups({"runs": runs}) == {}, "no two runs share a group: each is drawn as itself"
    named_alike = {"runs": {"seeds (2 seeds)": runs["alone"], **{k: v for k, v in runs.items() if k != "alone"}},
                   "over_seeds": [group]}
    assert evaluate.run_groups(named_alike)["seeds/run-000"] == "seeds (2 seeds) (over seeds)", "a run alone keeps its own colour"
    evaluate.plot_results(result, {}, str(tmp_path))
    hist, robustness = figures[0].axes[0], figures[1].axes[0]
    assert [t.get_text() for t in hist.get_legend().get_texts()] == ["alone", "seeds (2 seeds)"]
    assert len(hist.patches) == 2 * 20, "two histograms of 20 bins: the run alone's and the group's"
    pooled = [p.get_height() for p in hist.patches[20:] if p.get_height()]
    assert pooled == [2.0], "both runs' four episodes in one bar, counted per run"
    assert [t.get_text() for t in robustness.get_legend().get_texts()] == ["alone (ellipse)", "seeds (2 seeds) (ellipse)"]
    assert len(robustness.lines) == 3 and robustness.lines[1].get_color() == robustness.lines[2].get_color()
    # what the band and the thin lines are (a run alone's band: its episodes' std)
    assert robustness.get_title() == ("robustness: each run's mean over episodes, band ±1 std\n"
                                      "thin lines: a group's runs (their mean and spread: the over-seeds figure)")

    # the learning curves: one colour per group, a line per run; the legend names the groups' colours,
    # then the phases' line styles
    rows = lambda k: [{"env_steps": s, "eval/return_phase0": k * s, "eval/return_phase1": k * s / 2,
                       "eval/env_steps": s} for s in (1, 2)]
    plot_learning_curves({n: rows(i + 1) for i, n in enumerate(runs)}, str(tmp_path / "c.png"), ("lift", "target"),
                         groups=evaluate.run_groups(result))
    panel = figures[-1].axes[0]
    assert [t.get_text() for t in panel.get_legend().get_texts()] == ["alone", "seeds (2 seeds)", "phase 0 (lift)",
                                                                                 "phase 1 (target)"]
    curves = [line for line in panel.lines if len(line.get_xdata())]
    assert len(curves) == 6 and len({line.get_color() for line in curves}) == 2
    assert sorted(line.get_gid() for line in curves) == sorted(["alone: phase 0 (lift)", "alone: phase 1 (target)"]
                                                               + ["seeds (2 seeds): phase 0 (lift)", "seeds (2 seeds): phase 1 (target)"] * 2)
    for ax in (hist, robustness, panel):  # each legend under its panel's x label, where it hides no curve or bar
        assert ax.get_legend().get_window_extent().y1 <= ax.xaxis.label.get_window_extent().y0


def test_a_group_keeps_one_colour_in_every_figure(tmp_path, saved_figures):
    """over_seeds lists a sweep's groups best first, the other figures in run order: a group's
    colour must be the same in all of them (msac was blue in over_seeds.png, orange elsewhere)."""
    import matplotlib.colors

    figures = saved_figures
    entry = lambda reward: {"trajectories": {"ellipse": {"on_target_ratio": [reward, reward]}}, "trained_on": "ellipse",
                            "robustness": [{"magnitude": m, "target_reward_mean": reward, "target_reward_std": 0.1}
                                           for m in (0.0, 5.0)]}
    runs = {f"algos/run-00{i}": entry(0.3 + 0.2 * i) for i in range(4)}  # cmsac seeds 0, 1; msac seeds 0, 1
    group = lambda name, members, reward: {
        "sweep": "algos", "settings": {"algo.name": name}, "seeds": [0, 1], "runs": members,
        "mean": {"ellipse/target_reward": reward, "disturbance 0.0/target_reward": reward,
                 "disturbance 5.0/target_reward": reward},
        "std": {"ellipse/target_reward": 0.1, "disturbance 0.0/target_reward": 0.1, "disturbance 5.0/target_reward": 0.1}}
    result = {"runs": runs, "over_seeds": [group("msac", ["algos/run-002", "algos/run-003"], 0.8),  # best first
                                           group("cmsac", ["algos/run-000", "algos/run-001"], 0.4)]}
    metrics = {n: [{"env_steps": s, "eval/return_phase0": s, "eval/env_steps": s} for s in (1, 2)] for n in runs}
    evaluate.plot_results(result, metrics, str(tmp_path))
    hist, robustness, (bars, curves), curves_panel = (figures[0].axes[0], figures[1].axes[0], figures[2].axes,
                                                     figures[3].axes[0])
    hex_of = lambda c: matplotlib.colors.to_hex(c)
    seen = {
        "hist": [hex_of(hist.patches[0].get_facecolor()), hex_of(hist.patches[20].get_facecolor())],
        "robustness": [hex_of(robustness.lines[0].get_color()), hex_of(robustness.lines[2].get_color())],
        "over_seeds bars": [hex_of(bars.patches[1].get_facecolor()), hex_of(bars.patches[0].get_facecolor())],
        "over_seeds curves": [hex_of(curves.lines[1].get_color()), hex_of(curves.lines[0].get_color())],
        "learning curves": [hex_of(curves_panel.lines[0].get_color()), hex_of(curves_panel.lines[2].get_color())],
    }  # each: [cmsac's, msac's]
    assert len({tuple(v) for v in seen.values()}) == 1 and len(set(seen["hist"])) == 2, seen
    assert robustness.get_title() == ("robustness: each run's mean over episodes\n"
                                      "thin lines: a group's runs (their mean and spread: the over-seeds figure)"), "no run alone: no band"
    assert "whiskers ±1 sample std" in bars.get_title() and "band ±1 sample std" in curves.get_title()


def test_separate_runs_keep_one_colour_and_a_single_evaluation_shows(tmp_path, saved_figures):
    from cmsac_jax.runner import plot_learning_curves

    figures = saved_figures
    rows = [{"env_steps": s, "eval/return_phase0": 0.1 * s, "eval/return_phase1": 0.2 * s,
             "eval/square/return_phase1": 0.05 * s} for s in (1, 2)]
    once = [dict(rows[0]), {"env_steps": 2, "eval/return_phase0": 0.3, "eval/return_phase1": 0.1,
                            "eval/square/return_phase1": 0.2, "eval/triangle/return_phase1": 0.4}]
    plot_learning_curves({"a": rows, "b": once}, str(tmp_path / "c.png"), ("lift", "target"))
    returns, variants = figures[0].axes[0], figures[0].axes[-1]
    color = lambda ax, curve: {line.get_gid(): line.get_color() for line in ax.lines}[curve]  # gid: which curve
    for run in ("a", "b"):  # a run's colour is the same for both phases and in both panels
        assert color(returns, f"{run}: phase 0 (lift)") == color(returns, f"{run}: phase 1 (target)") \
               == color(variants, f"{run}: square")
    assert color(returns, "a: phase 0 (lift)") != color(returns, "b: phase 0 (lift)")
    triangle = next(line for line in variants.lines if line.get_gid() == "b: triangle")
    assert len(triangle.get_xdata()) == 1 and triangle.get_marker() == "o", "one point: drawn as a marker"


def test_an_msac_run_drawn_in_one_panel_is_named_with_the_other_runs(tmp_path, saved_figures):
    """The runs' colours go under the figure together: an MSAC run has no constraint panels, and was
    left in the returns panel's legend while the C-MSAC runs were named under the figure."""
    from cmsac_jax.runner import plot_learning_curves

    cmsac = [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": s, "J/phase0": s, "threshold/phase0": 1.0,
              "phase_fraction/phase0": 0.5} for s in (1, 2)]
    msac = [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": s / 2} for s in (1, 2)]
    plot_learning_curves({"cmsac": cmsac, "msac": msac}, str(tmp_path / "c.png"), ("lift",), evaluated={"cmsac": 2, "msac": 2})
    (fig,) = saved_figures
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["cmsac", "msac"]
    for ax in fig.axes:
        assert not {"cmsac", "msac"} & {t.get_text() for t in ax.get_legend().get_texts()}


def test_the_learning_curves_mark_the_evaluated_checkpoint(tmp_path, saved_figures):
    from cmsac_jax.runner import plot_learning_curves

    figures = saved_figures
    entry = lambda step: {"trajectories": {"ellipse": {"on_target_ratio": [0.5, 0.6]}}, "trained_on": "ellipse",
                          "robustness": [{"magnitude": 0.0, "target_reward_mean": 0.5, "target_reward_std": 0.1}],
                          "step": step}
    rows = [{"env_steps": s, "eval/return_phase0": 0.1 * s, "eval/env_steps": s} for s in (1000, 2000, 3000)]
    evaluate.plot_results({"runs": {"a": entry(2000), "b": entry(2000)}}, {"a": rows, "b": rows}, str(tmp_path))
    hist, returns = figures[0].axes[0], figures[-1].axes[0]
    assert all(float(t).is_integer() for t in hist.get_yticks()), "a run's episodes: whole counts"
    mark = [line for line in returns.lines if line.get_gid() == "evaluated"]
    assert len(mark) == 1 and list(mark[0].get_xdata()) == [2000, 2000], "both runs at one step: one line"
    assert "evaluated (env step 2,000)" in [t.get_text() for t in returns.get_legend().get_texts()]

    plot_learning_curves({"a": rows, "b": rows}, str(tmp_path / "c.png"), evaluated={"a": 1000, "b": 3000})
    returns = figures[-1].axes[0]
    color = {line.get_gid(): (line.get_color(), line.get_xdata()[0]) for line in returns.lines if len(line.get_xdata())}
    assert color["a: evaluated"] == (color["a: phase 0"][0], 1000) and color["b: evaluated"] == (color["b: phase 0"][0], 3000)
    assert "evaluated (each run's step, in its colour)" in [t.get_text() for t in returns.get_legend().get_texts()]


def test_sigterm_stops_an_evaluation_as_ctrl_c_does(tmp_path, monkeypatch):
    """`timeout`, `kill` and schedulers send SIGTERM: the evaluation stops at its next check (here
    the one after its runs), on Ctrl-C's path, which removes the incomplete folder (Python's
    default ended the process and left it, refusing the same command after)."""
    import signal

    from cmsac_jax import interrupts

    monkeypatch.setattr(interrupts, "_requested", [])
    out = tmp_path / "eval"

    def names(runs):  # a SIGTERM arrives mid-evaluation, once a file is written
        (out / "eval.json").write_text("{")
        os.kill(os.getpid(), signal.SIGTERM)
        return []

    monkeypatch.setattr(evaluate, "file_names", names)
    outer = signal.getsignal(signal.SIGTERM)
    try:
        interrupts.stop_on_sigterm()
        with pytest.raises(KeyboardInterrupt):
            evaluate.run_evaluation([], ["ellipse"], [], 1, str(out), None, progress=False)
    finally:
        signal.signal(signal.SIGTERM, outer)
    assert not out.exists() and interrupts.exit_status() == 143


def test_eval_md_says_when_the_videos_were_skipped(evaluated, tmp_path):
    """--video whose rendering failed: the evaluation stands, and eval.md says why it has no videos
    (it used to say nothing; only eval.json's video_skipped and a line on stderr did)."""
    _, out, _ = evaluated
    result = json.loads((out / "eval.json").read_text())
    assert result["videos"] and "video_skipped" not in result
    result |= {"videos": [], "video_skipped": "videos skipped (the evaluation itself is complete): no OpenGL context"}
    evaluate.write_markdown(result, str(tmp_path / "eval.md"))
    md = (tmp_path / "eval.md").read_text()
    assert md.endswith("## Videos\n\nvideos skipped (the evaluation itself is complete): no OpenGL context\n"), md[-300:]


def test_video_on_a_machine_without_egl_evaluates_and_says_why_there_are_none(smoke_run, tmp_path, monkeypatch,
                                                                           capsys):
    """A GPU machine with no EGL library: with MUJOCO_GL=egl set, as --video set it, importing mujoco
    itself failed (an AttributeError in PyOpenGL), so evaluate.py crashed before evaluating anything.
    Without an EGL library it leaves MUJOCO_GL unset, evaluates, and names what to install."""
    monkeypatch.setattr(evaluate, "GL_PROBLEM", evaluate.NO_EGL)  # as the import found it on that machine
    out = tmp_path / "o"
    assert evaluate.main(["--run", str(smoke_run[0]), "--trajectories", "ellipse", "--episodes", "2",
                          "--disturbance", "", "--video", "--out", str(out), "--no-progress"]) == 0
    result = json.loads((out / "eval.json").read_text())
    assert result["videos"] == [] and not list(out.glob("*.mp4"))
    assert result["video_skipped"] == "videos skipped (the evaluation itself is complete): " + evaluate.NO_EGL
    assert np.isfinite(result["runs"]["smoke"]["trajectories"]["ellipse"]["target_reward_mean"]), "evaluated all the same"
    captured = capsys.readouterr()
    assert "note: --video: this machine has no EGL library (libEGL.so.1)" in captured.err
    assert "no videos: this machine cannot render offscreen" in captured.out, "not called a failed rendering"
    assert "## Videos\n\nvideos skipped (the evaluation itself is complete): this machine has no EGL library" in \
        (out / "eval.md").read_text()


def test_mujoco_gl_egl_set_on_a_machine_without_egl_is_refused_naming_the_fix(smoke_run, tmp_path, monkeypatch,
                                                                            capsys):
    monkeypatch.setenv("MUJOCO_GL", "egl")
    monkeypatch.setattr(evaluate, "egl_missing", lambda: True)
    assert evaluate.main(["--run", str(smoke_run[0]), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "MUJOCO_GL=egl is set, but this machine has no EGL library (libEGL.so.1)" in err, err
    assert "or unset MUJOCO_GL (evaluate.py then evaluates without videos)" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_the_egl_probe_finds_the_library_that_renders_the_videos_here(evaluated):
    """The videos of `evaluated` were rendered with MUJOCO_GL=egl: the probe must find that EGL."""
    _, out, _ = evaluated
    assert json.loads((out / "eval.json").read_text())["videos"]
    assert not evaluate.egl_missing()


def test_a_run_that_may_still_be_training_is_named(tmp_path, capsys):
    """No summary.json, or one of fewer env steps than its latest checkpoint (a --resume to a longer
    run, going on or stopped): the run is named, as its checkpoint may not be its last."""
    from types import SimpleNamespace

    def run(name, summarized, checkpoint):
        path = tmp_path / name
        (path / "checkpoints" / str(checkpoint)).mkdir(parents=True)
        if summarized is not None:
            (path / "summary.json").write_text(json.dumps({"env_steps": summarized}))
        cfg = SimpleNamespace(train=SimpleNamespace(total_env_steps=2_000_000))
        return SimpleNamespace(name=name, path=str(path), step=checkpoint, cfg=cfg)

    evaluate.say_steps([run("training", None, 400), run("resumed", 100_000, 106_800), run("done", 400, 400)], best=False)
    err = capsys.readouterr().err
    assert "note: training has no summary.json: it may still be training (to env step 2,000,000)" in err
    assert ("note: resumed's summary.json is of env step 100,000, but it has trained on to a checkpoint of step "
            "106,800: a --resume may still be training it (to env step 2,000,000)") in err
    assert "note: done" not in err


def test_the_learning_curves_share_one_env_step_axis(tmp_path, saved_figures):
    """The estimates and fractions start at learning_starts, the evaluations at step 0: every panel
    spans the same env steps, so their ticks line up."""
    from cmsac_jax.runner import plot_learning_curves

    rows = [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": s / 1e3}
            | ({"J/phase0": s, "threshold/phase0": 1.0, "phase_fraction/phase0": 1.0} if s >= 400 else {})
            for s in (0, 400, 800, 1200)]
    plot_learning_curves({"run": rows}, str(tmp_path / "c.png"), ("lift",))
    (fig,) = saved_figures
    assert len({ax.get_xlim() for ax in fig.axes}) == 1 and fig.axes[1].get_xlim()[0] <= 0


def test_legends_hide_no_curve_and_no_other_legend(tmp_path, saved_figures):
    """Panels with the same entries share one legend under the figure; panels with their own each
    get theirs under their x label, in one column where two would run into the next panel's, and
    the runs' colours, which every panel names, are named once under the figure."""

    from cmsac_jax.runner import plot_learning_curves

    figures = saved_figures
    rows = lambda k: [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": k * s, "eval/return_phase1": k * s / 2,
                       "J/phase0": s, "J/phase1": s, "threshold/phase0": 1.0, "phase_fraction/phase0": 0.5,
                       "phase_fraction/phase1": 0.5} for s in (1, 2)]
    runs = {f"cmsac-long-sweep-name-{i}/run-00{i}": rows(i + 1) for i in range(6)}
    plot_learning_curves(runs, str(tmp_path / "shared.png"), ("lift", "target"))
    plot_learning_curves(runs, str(tmp_path / "own.png"), ("lift", "target"), best={"cmsac-long-sweep-name-0/run-000": 2})
    shared, own = figures
    assert len(shared.legends) == 1 and not any(ax.get_legend() for ax in shared.axes)
    assert len(shared.legends[0].get_texts()) == 8, "a colour per run, then a line style per phase: 6 + 2, not 6 x 2"
    lowest = min(ax.xaxis.label.get_window_extent().y0 for ax in shared.axes)
    assert shared.legends[0].get_window_extent().y1 <= lowest
    legends = [ax.get_legend().get_window_extent() for ax in own.axes]
    assert len(legends) == 3 and not any(a.overlaps(b) for a, b in zip(legends, legends[1:]))
    # the panels' entries differ (the best/ mark): the runs' colours are still named once, under the figure
    assert [t.get_text() for t in own.legends[0].get_texts()] == list(runs)
    assert not any(t.get_text() in runs for ax in own.axes for t in ax.get_legend().get_texts())
    assert own.legends[0].get_window_extent().y1 <= min(ax.get_legend().get_window_extent().y0 for ax in own.axes)
    for ax in own.axes:
        assert ax.get_legend().get_window_extent().y1 <= ax.xaxis.label.get_window_extent().y0
    # two panels a row (three in one made a figure too wide for a paper's page), and a panel of the
    # next row starts below the legend above it
    assert len({round(ax.get_position().x0, 3) for ax in own.axes}) == 2
    upper, _, lower = own.axes
    assert upper.get_legend().get_window_extent().y0 >= lower.title.get_window_extent().y1
    # the figure grew by its legends' height, and the panels kept theirs (they had shrunk, then collapsed,
    # with legends of many runs)
    for fig in (shared, own):
        assert min(ax.get_window_extent().height for ax in fig.axes) / fig.dpi > 2.4


@pytest.mark.parametrize("stop_signal", ["SIGINT", "SIGTERM"])
def test_a_stop_while_the_evaluation_program_compiles_or_runs_comes_at_once(monkeypatch, stop_signal):
    """evaluate.py compiled and ran its evaluation program in the main thread: a SIGTERM there waited
    for both to end (13.1 s on the smoke run on this CPU, docs/bench/cpu-2026-12-24-s46/), since
    XLA holds no GIL and checks no flag. They run in a thread of their own now (`interrupts.wait_for`):
    the stop comes within a wait's moment, and the work left running is noted for the exit."""
    import signal
    import threading
    import time

    from cmsac_jax import interrupts

    monkeypatch.setattr(interrupts, "_requested", [])
    monkeypatch.setattr(interrupts, "_left_running", [])
    started, release = threading.Event(), threading.Event()

    def program():  # as XLA compiling or running the program: blocks, holding no lock Python sees
        started.set()
        release.wait(30)
        return "done"

    outer = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal
    interrupts.stop_on_sigterm()
    sender = threading.Thread(target=lambda: started.wait(20) and os.kill(os.getpid(), getattr(signal, stop_signal)))
    t = time.perf_counter()
    sender.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            interrupts.wait_for(program, "evaluating")
        assert time.perf_counter() - t < 15, "stopped while the program went on"
        assert interrupts._left_running == ["evaluating"] and not release.is_set()
    finally:
        release.set()
        sender.join()
        for s, handler in outer.items():
            signal.signal(s, handler)
    interrupts._requested.clear()  # the stop above is over
    assert interrupts.wait_for(lambda: 7, "evaluating") == 7, "no stop: the value comes back"
    with pytest.raises(ZeroDivisionError):
        interrupts.wait_for(lambda: 1 / 0, "evaluating")  # the program's own error is raised as it was


def test_the_evaluation_program_compiles_and_runs_where_a_stop_does_not_wait_for_it(smoke_run, tmp_path,
                                                                                    monkeypatch):
    """evaluate.py's program goes through `interrupts.wait_for` (the test above), once a program."""
    from cmsac_jax import interrupts

    waited = []
    monkeypatch.setattr(interrupts, "wait_for", lambda fn, what: waited.append(what) or fn())
    assert evaluate.main(["--run", str(smoke_run[0]), "--trajectories", "ellipse", "--episodes", "2",
                          "--disturbance", "", "--out", str(tmp_path / "o"), "--no-progress"]) == 0
    assert waited == ["evaluating"]
