"""The config tree: typed loading, overrides, and errors that name the key and what is allowed."""

import os

import pytest
import yaml

from cmsac_jax import config as config_lib
from cmsac_jax.config import ConfigError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIGS = sorted(f for f in os.listdir(os.path.join(ROOT, "configs")) if f.endswith(".yaml"))


def test_defaults_match_the_paper():
    a = config_lib.AlgoConfig()
    assert a.hidden_sizes == (256, 256)
    assert a.actor_lr == a.critic_lr == 3e-4
    assert a.gamma == 0.99
    assert a.constraint_reward == 0.9
    assert a.num_init_states == 40
    assert a.msac_weights == (0.85, 0.16) and a.msac_bias == -0.1


def test_override_parses_yaml_values():
    raw = config_lib.load_raw(None, ["train.num_envs=8", "algo.actor_lr=1e-3", "algo.hidden_sizes=[32,32]",
                                     "algo.name=msac", "sweep.seed=[0,1,2]"])
    cfg = config_lib.build(raw)
    assert cfg.train.num_envs == 8
    assert cfg.algo.actor_lr == 1e-3
    assert cfg.algo.hidden_sizes == (32, 32)
    assert cfg.algo.name == "msac"
    assert cfg.sweep.axes == {"seed": (0, 1, 2)}


def test_sweep_shorthand_in_yaml(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("sweep:\n  seed: [0, 1]\n  algo.tau: [0.01, 0.005]\n")
    cfg = config_lib.load(str(p))
    assert cfg.sweep.axes == {"seed": (0, 1), "algo.tau": (0.01, 0.005)}


def test_sweep_values_are_typed_as_their_keys():
    """YAML reads `1e-3` as a string; the axis holds the number, so sweep.json and config.yaml do too."""
    cfg = config_lib.load(None, ["sweep.algo.actor_lr=[1e-3,3e-4]", "sweep.seed=[0,1]"])
    assert cfg.sweep.axes == {"algo.actor_lr": (0.001, 0.0003), "seed": (0, 1)}
    assert yaml.safe_load(config_lib.dump(cfg))["sweep"]["axes"]["algo.actor_lr"] == [0.001, 0.0003]


@pytest.mark.parametrize(
    "override, message",
    [
        ("train.num_env=8", "train.num_env: unknown key; allowed keys are seed, num_envs"),
        ("trian.num_envs=8", "trian: unknown key; allowed keys are env, algo, train, sweep"),
        ("train.num_envs=many", "train.num_envs: expected an integer, got 'many'"),
        ("train.num_envs=2.5", "train.num_envs: expected an integer"),
        ("algo.actor_lr=fast", "algo.actor_lr: expected a number"),
        ("algo.name=ppo", "algo.name: 'ppo' is not allowed; choose one of 'cmsac', 'msac'"),
        ("algo.critic_update=some", "algo.critic_update: 'some' is not allowed; choose one of 'selected', 'all'"),
        ("algo.gamma=1.5", "algo.gamma: must be in (0, 1), got 1.5"),
        ("algo.actor_lr=inf", "algo.actor_lr: must be a finite number > 0, got inf"),
        ("algo.init_alpha=-1", "algo.init_alpha: must be a finite number > 0, got -1.0"),
        ("algo.msac_bias=nan", "algo.msac_bias: must be a finite number, got nan"),
        ("algo.target_entropy=-inf", "algo.target_entropy: must be a finite number, got -inf"),
        ("algo.msac_weights=[0.85,nan]", "algo.msac_weights: must be finite numbers, got [0.85, nan]"),
        ("train.learning_starts=200000", "train.learning_starts: must be below train.total_env_steps=200000, got "
                                         "200000: the run would end before its first update"),
        ("train.total_env_steps=1e6x", "train.total_env_steps: expected an integer, got '1e6x'"),
        ("train.num_envs=0", "train.num_envs: must be > 0, got 0"),
        ("algo.hidden_sizes=[32,x]", "algo.hidden_sizes[1]: expected an integer"),
        ("train.buffer_capacity=10", "train.buffer_capacity: must hold at least one step of every copy"),
        ("train.num_envs", "expected KEY=VALUE"),
        ("train.update_unroll=3", "train.update_unroll: must be > 0 and divide train.updates_per_step=1, got 3"),
        ("algo.matmul_precision=fp8", "algo.matmul_precision: 'fp8' is not allowed; choose one of 'default', 'bfloat16'"),
        ("sweep.seed=3", "sweep.seed: a sweep axis takes a list of values, got 3; write [3], or set the one value "
                         "without a sweep (train.seed=3)"),
        ("sweep.algo.tau=0.01", "sweep.algo.tau: a sweep axis takes a list of values, got 0.01; write [0.01]"),
        ("sweep.seed=0,1", "sweep.seed: a sweep axis takes a list of values, got '0,1'; write [0,1] (in brackets, "
                           "quoted for the shell: --set 'sweep.seed=[0,1]')"),
        ("train.eval_trajectories=square", "train.eval_trajectories: expected a list of str, got 'square'; write "
                                           "[square] (in brackets"),
    ],
)
def test_bad_values_name_the_key(override, message):
    with pytest.raises(ConfigError) as e:
        config_lib.load(None, [override])
    assert message in str(e.value)


def test_integers_may_be_written_as_whole_floats():
    """22.5e6 env steps, as the paper writes them (YAML reads 22.5e6 as a string)."""
    cfg = config_lib.load(None, ["train.total_env_steps=22.5e6", "train.num_envs=64.0"])
    assert cfg.train.total_env_steps == 22_500_000 and isinstance(cfg.train.total_env_steps, int)
    assert cfg.train.num_envs == 64 and isinstance(cfg.train.num_envs, int)


@pytest.mark.parametrize(
    "override, message",
    [
        ("env.params.episode_length=0", "env.params.episode_length: must be > 0, got 0"),
        ("env.params.ellipse_axis_max=0.5", "env.params.ellipse_axis_max: 0.5 leaves less than two ball radii"),
        ("env.params.ellipse_axis_min=0.4", "env.params: need 0 < ellipse_axis_min <= ellipse_axis_max"),
    ],
)
def test_the_envs_own_range_checks_are_config_errors_named_by_key(override, message):
    import envs

    with pytest.raises(ConfigError) as e:
        config_lib.build(config_lib.load_raw(None, [override]), envs.config_class("tray_balance"))
    assert message in str(e.value)


def test_missing_config_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        config_lib.load(str(tmp_path / "nope.yaml"))


def test_dump_round_trips():
    cfg = config_lib.load(None, ["algo.hidden_sizes=[8]", "env.params={force_scale: 50.0}"])
    import yaml

    again = config_lib.build(yaml.safe_load(config_lib.dump(cfg)))
    assert again == cfg


@pytest.mark.parametrize("name", CONFIGS)
def test_shipped_configs_load(name):
    import envs

    raw = config_lib.load_raw(os.path.join(ROOT, "configs", name))
    cfg = config_lib.build(raw, envs.config_class(raw.get("env", {}).get("name", "tray_balance")))
    assert cfg.env.trajectory in envs.TRAINING_TRAJECTORIES, "evaluation-only paths are never trained on"
