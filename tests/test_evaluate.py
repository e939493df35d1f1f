"""evaluate.py on a checkpoint of configs/smoke.yaml: outputs, exactness, metrics, bad input, video."""

import json
import os

import jax
import numpy as np
import pytest

import envs
import evaluate
from conftest import run_cli
from envs.controllers import hold_level

T = 50  # the smoke config's episode length


@pytest.fixture(scope="module")
def evaluated(smoke_run, tmp_path_factory):
    run, _ = smoke_run
    out = tmp_path_factory.mktemp("eval") / "first"
    proc = run_cli("evaluate.py", "--run", str(run), "--run", str(run), "--trajectories", "ellipse,square",
                   "--episodes", "6", "--disturbance", "0,10", "--video", "--out", str(out), "--no-progress",
                   check=True)
    return run, out, proc


def test_all_outputs_appear_with_their_keys(evaluated):
    run, out, _ = evaluated
    result = json.loads((out / "eval.json").read_text())
    assert len(result["runs"]) == 2, "two --run flags are compared side by side"
    for entry in result["runs"].values():
        assert set(entry["trajectories"]) == {"ellipse", "square"}
        for t in entry["trajectories"].values():
            for key in ("target_reward_mean", "target_reward_std", "lift_reward_mean", "on_target_ratio_mean",
                        "episodes", "terminations"):
                assert key in t
            assert t["episodes"] == 6 and 0.0 <= t["target_reward_mean"] <= 1.0
        assert [e["magnitude"] for e in entry["robustness"]] == [0.0, 10.0]
        assert {"magnitude", "target_reward_mean", "target_reward_std"} <= set(entry["robustness"][0])
    md = (out / "eval.md").read_text()
    assert "| square |" in md and "Robustness" in md
    for png in ("on_target_hist.png", "robustness.png", "learning_curves.png"):
        assert (out / png).stat().st_size > 10_000, png


def test_video_has_one_frame_per_step_and_is_not_blank(evaluated):
    import imageio.v3 as iio

    _, out, _ = evaluated
    videos = sorted(p for p in os.listdir(out) if p.endswith(".mp4"))
    assert len(videos) == 4, videos  # 2 runs x 2 trajectories
    frames = iio.imread(out / videos[0])
    assert frames.shape[0] == T
    assert frames.std() > 10, "a blank video"
    assert not np.array_equal(frames[0], frames[-1]), "the scene moves"


def test_two_evaluations_agree_exactly(evaluated, tmp_path):
    run, out, _ = evaluated
    again = tmp_path / "again"
    assert evaluate.main(["--run", str(run), "--trajectories", "square", "--episodes", "6", "--disturbance", "",
                          "--out", str(again), "--no-progress"]) == 0
    first = next(iter(json.loads((out / "eval.json").read_text())["runs"].values()))
    second = next(iter(json.loads((again / "eval.json").read_text())["runs"].values()))
    assert first["trajectories"]["square"] == second["trajectories"]["square"]


@pytest.fixture(scope="module")
def tray_env():
    return envs.make("tray_balance", trajectory="ellipse", episode_length=T)


def test_random_policy_scores_below_holding_the_tray_level(tray_env):
    random = evaluate.evaluate_policy(
        tray_env, lambda obs, key: jax.random.uniform(key, obs.shape[:-1] + (12,), minval=-1, maxval=1), 8)
    hold = hold_level(tray_env)
    level = evaluate.evaluate_policy(tray_env, lambda obs, key: hold(obs), 8)
    assert evaluate.summarize(level)["lift_reward_mean"] > 0.9
    assert evaluate.summarize(random)["lift_reward_mean"] < 0.3
    assert np.all(level["length"] == T), "holding the tray level survives the whole episode"


def test_disturbance_lowers_the_scripted_controllers_lift_reward(tray_env):
    hold = hold_level(tray_env)
    per = evaluate.evaluate_policy(tray_env, lambda obs, key: hold(obs), 4, disturbance=[0.0, 40.0])
    assert per["lift_reward"].shape == (2, 4)
    assert per["lift_reward"][1].mean() < per["lift_reward"][0].mean()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--run", "configs"], "not a run folder (no config.yaml)"),
        (["--trajectories", "ellipse,circle"], "--trajectories: unknown circle"),
        (["--episodes", "0"], "--episodes: must be > 0"),
        (["--disturbance", "0,-1"], "--disturbance: magnitudes must be >= 0"),
        (["--disturbance", "a,b"], "--disturbance: cannot read"),
        (["--step", "7"], "--step 7: "),
    ],
)
def test_bad_input_is_refused_with_its_message(smoke_run, tmp_path, capsys, args, message):
    run, _ = smoke_run
    base = [] if args[0] == "--run" else ["--run", str(run)]
    out = tmp_path / "never"
    assert evaluate.main([*base, *args, "--out", str(out), "--no-progress"]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_existing_output_folder_is_never_overwritten(evaluated, capsys):
    run, out, _ = evaluated
    before = (out / "eval.json").read_text()
    assert evaluate.main(["--run", str(run), "--out", str(out), "--no-progress"]) == 2
    assert "never overwritten" in capsys.readouterr().err
    assert (out / "eval.json").read_text() == before


def test_a_checkpoint_that_does_not_match_its_config_is_refused(smoke_run, tmp_path, capsys):
    import shutil

    run = tmp_path / "edited"
    shutil.copytree(smoke_run[0], run)
    cfg = (run / "config.yaml").read_text().replace("- 32\n  - 32", "- 16\n  - 16")
    (run / "config.yaml").write_text(cfg)
    assert evaluate.main(["--run", str(run), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    assert "does not match the shapes of its config.yaml" in capsys.readouterr().err
