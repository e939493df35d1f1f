"""The typed configuration tree: frozen dataclasses, loaded from YAML, overridable by `key=value`.

Every error names the offending key and what is allowed, and is raised before anything is
compiled. The `env` section is validated against the dataclass that the environment registry
provides (the learner library itself knows nothing about any particular environment).
"""

from __future__ import annotations

import collections.abc
import dataclasses
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Any, Literal, Mapping

import yaml


class ConfigError(ValueError):
    """A configuration value is unknown, of the wrong type, or out of range."""


@dataclass(frozen=True)
class AlgoConfig:
    """The learner: C-MSAC (phases as constraints) or MSAC (one critic set on a combined reward)."""

    name: Literal["cmsac", "msac"] = "cmsac"
    hidden_sizes: tuple[int, ...] = (256, 256)
    actor_lr: float = 3e-4
    critic_lr: float = 3e-4
    alpha_lr: float = 3e-4
    gamma: float = 0.99
    tau: float = 0.005
    init_alpha: float = 0.1
    # None means -agent_action_size, the usual SAC heuristic.
    target_entropy: float | None = None
    batch_size: int = 256
    # Per-step constraint level r0; d_k = sum_{t<T} gamma^t r0 (paper Eq. 5).
    constraint_reward: float = 0.9
    # T in Eq. 5; None means the environment's episode length.
    constraint_horizon: int | None = None
    # m in Eq. 6: reset states drawn per constraint estimate.
    num_init_states: int = 40
    # "selected": update only the chosen phase's critics (paper text); "all": every phase (CRPO).
    critic_update: Literal["selected", "all"] = "all"
    # Which critics the actor step is taken against: "updated" (this update's critic step first,
    # as in the SAC paper's algorithm) or "previous" (the critics before it, as Brax's SAC does),
    # which makes the critic and actor steps independent so that a GPU may run them at once.
    actor_critics: Literal["updated", "previous"] = "updated"
    # Whether the constraint phases' critics include the entropy bonus of Eq. 3 (soft Q). Off by
    # default: a soft Q sits about alpha * |target_entropy| / (1 - gamma) below the reward return
    # that the threshold d_k measures, which would make "constraint met" depend on alpha.
    soft_constraint_critics: bool = False
    # Which violated constraint to optimize when several are violated (Eq. 7 leaves it open).
    violated_choice: Literal["first", "most_violated"] = "first"
    # MSAC reward: sum_k msac_weights[k] * r_k + msac_bias (paper: 0.85 r_lift + 0.16 r_target - 0.1).
    msac_weights: tuple[float, ...] = (0.85, 0.16)
    msac_bias: float = -0.1
    # Matrix products of the networks (acting and updates; never the physics or the IK):
    # "default" is XLA's float32 (TF32 tensor cores on NVIDIA GPUs since Ampere); "bfloat16"
    # rounds both operands to bfloat16 and accumulates in float32 (jax's BF16_BF16_F32 preset):
    # 11% more updates/s on an H100, but paper runs learned worse with it (docs/performance.md).
    matmul_precision: Literal["default", "bfloat16"] = "default"
    # How the networks' passes are compiled: "xla" (flax layers, XLA's kernels) or "pallas"
    # (every stacked forward and backward pass as one hand-written Pallas kernel, GPU only;
    # the same numbers up to float rounding; 0.33x the updates/s of "xla" on an H100 at its
    # fastest shape; docs/performance.md).
    network_kernel: Literal["xla", "pallas"] = "xla"
    # How the critics' passes are written (the same numbers either way, up to float rounding):
    # "per_critic_selected" (default): every critic reads its own copy of its input, and the
    # actor step gathers each agent's selected-phase critics (the fewest bytes moved of the
    # three, as XLA compiles the update for an H100; on an H100 with the dot merger off, the
    # GPU default, 6,390 updates/s against per_critic's 6,019, and a 16-run sweep at 3.80x one
    # run's time against 4.13x: docs/performance.md, session 49; on this CPU 1.22-1.25x
    # per_critic's update with the default config's networks at batch 512, session 48's rows
    # in docs/learner.md);
    # "per_critic": per_critic_selected's inputs, and the actor step runs every phase's critics
    # and keeps the selected phase's values (the default before session 49);
    # "shared": the critics that see one input read one copy of it, and the actor step gathers
    # as per_critic_selected's does (the fewest operations: the fastest update on a CPU with the
    # paper's networks, with train.py's loop as fast as the others there: docs/learner.md).
    critic_inputs: Literal["shared", "per_critic", "per_critic_selected"] = "per_critic_selected"


@dataclass(frozen=True)
class TrainConfig:
    """The compiled loop: how many copies, how long, and when Python wakes up."""

    seed: int = 0
    num_envs: int = 64
    # Rounded up to whole chunks (chunk_iterations x num_envs env steps each).
    total_env_steps: int = 200_000
    # G: gradient updates per vectorized env step (all copies step once per iteration).
    updates_per_step: int = 1
    # Env steps (summed over copies) collected with a uniform random policy before updates start.
    learning_starts: int = 5_000
    buffer_capacity: int = 100_000
    # Iterations (one env step of every copy + G updates) per compiled chunk.
    chunk_iterations: int = 100
    # Evaluation, logging and checkpointing happen at chunk boundaries, every so many env steps.
    eval_every: int = 50_000
    eval_episodes: int = 100
    # Paths evaluated besides the training one (unseen ones: [square, triangle]), the same episodes
    # of each in the same program, reported as eval/<path>/... (train.py; docs/environment.md).
    eval_trajectories: tuple[str, ...] = ()
    checkpoint_every: int = 50_000
    keep_checkpoints: int = 3
    # Also keep the actor of the best evaluation since training began in <run>/best/, by the
    # measure that ranks a sweep's runs (the tray: eval/target_reward on the training path);
    # `evaluate.py --step best` evaluates it.
    keep_best: bool = True
    # How many of an iteration's updates_per_step gradient updates one loop body holds
    # (lax.scan's unroll; it must divide updates_per_step). Same results, another program.
    update_unroll: int = 1
    # Devices to train on (the first so many of jax.devices()); null: every visible device.
    # Results match one device's within float tolerance (see cmsac_jax/parallel.py).
    devices: int | None = None
    # Sweeps: how many of those devices split the run axis (independent learners); the other
    # factor, devices / run_devices, splits env copies and replay rows (one learner each).
    # null: as many as evenly divide both the run count and the devices. A single run uses 1.
    run_devices: int | None = None


@dataclass(frozen=True)
class EnvConfig:
    """Which environment to build; `params` are validated against the registry's dataclass."""

    name: str = "tray_balance"
    trajectory: str = "ellipse"
    params: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class SweepConfig:
    """Grid axes: each maps a dotted config key (or `seed`) to the values to try."""

    axes: Mapping[str, tuple[Any, ...]] = field(default_factory=dict)


@dataclass(frozen=True)
class Config:
    env: EnvConfig = field(default_factory=EnvConfig)
    algo: AlgoConfig = field(default_factory=AlgoConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    sweep: SweepConfig = field(default_factory=SweepConfig)


# --------------------------------------------------------------------------- typed conversion


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is Literal:
        return " | ".join(repr(a) for a in typing.get_args(tp))
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in typing.get_args(tp))
    if origin is tuple:
        args = typing.get_args(tp)
        return f"list of {_type_name(args[0])}" if args and args[-1] is Ellipsis else "list"
    if tp is type(None):
        return "null"
    return getattr(tp, "__name__", str(tp))


def convert(tp: Any, value: Any, key: str) -> Any:
    """Converts a YAML value to `tp`, raising ConfigError that names `key` on mismatch."""
    origin = typing.get_origin(tp)
    if tp is Any:
        return value
    if origin is Literal:
        allowed = typing.get_args(tp)
        if value not in allowed:
            raise ConfigError(f"{key}: {value!r} is not allowed; choose one of {', '.join(map(repr, allowed))}")
        return value
    if origin in (typing.Union, types.UnionType):
        errors = []
        for arg in typing.get_args(tp):
            try:
                return convert(arg, value, key)
            except ConfigError as e:
                errors.append(e)
        raise ConfigError(f"{key}: {value!r} is not a {_type_name(tp)}")
    if tp is type(None):
        if value is not None:
            raise ConfigError(f"{key}: expected null, got {value!r}")
        return None
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}: expected a {_type_name(tp)}, got {value!r}{_as_list_hint(value)}")
        args = typing.get_args(tp)
        if args and args[-1] is Ellipsis:
            return tuple(convert(args[0], v, f"{key}[{i}]") for i, v in enumerate(value))
        return tuple(value)
    if origin in (collections.abc.Mapping, dict) or tp in (dict, Mapping):
        if not isinstance(value, Mapping):
            raise ConfigError(f"{key}: expected a mapping, got {value!r}")
        args = typing.get_args(tp)
        if len(args) == 2:
            return {k: convert(args[1], v, f"{key}.{k}") for k, v in value.items()}
        return dict(value)
    if dataclasses.is_dataclass(tp):
        return from_dict(tp, value, key)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
        return value
    if tp is int:
        value = _yaml_number(value)  # 22.5e6 env steps
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        return value
    if tp is float:
        value = _yaml_number(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}: expected a number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key}: expected a string, got {value!r}")
        return value
    raise TypeError(f"unsupported config type {tp!r} at {key}")


def _yaml_number(value: Any) -> Any:
    """A number that YAML 1.1 read as a string (`1e-3`, `22.5e6`: an exponent without a dot or a
    sign) as a float; anything else as it is."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            pass
    return value


def from_dict(cls: type, data: Any, prefix: str = "") -> Any:
    """Builds dataclass `cls` from a mapping, rejecting unknown keys by name."""
    if data is None:
        data = {}
    if isinstance(data, cls):
        return data
    if not isinstance(data, Mapping):
        raise ConfigError(f"{prefix or 'config'}: expected a mapping, got {data!r}")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    for k in data:
        if k not in names:
            where = f"{prefix}.{k}" if prefix else str(k)
            raise ConfigError(f"{where}: unknown key; allowed keys are {', '.join(names)}")
    kwargs = {}
    for k, v in data.items():
        kwargs[k] = convert(hints[k], v, f"{prefix}.{k}" if prefix else k)
    try:
        return cls(**kwargs)
    except ValueError as e:  # a class's own range checks (the env's params): named by their key
        key, _, rest = str(e).partition(" ")
        if key in names and rest:
            raise ConfigError(f"{prefix}.{key}: {rest}" if prefix else f"{key}: {rest}") from None
        raise ConfigError(f"{prefix or 'config'}: {e}") from None


def to_dict(obj: Any) -> Any:
    """The inverse of from_dict, with tuples as lists (YAML- and JSON-friendly)."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, Mapping):
        return {k: to_dict(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_dict(v) for v in obj]
    return obj


# --------------------------------------------------------------------------- overrides


def parse_override(text: str) -> tuple[str, Any]:
    """`a.b=value` -> ("a.b", value), the value parsed as YAML (so `[0,1]`, `1e-3`, `true` work)."""
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected KEY=VALUE, for example --set train.num_envs=128")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ConfigError(f"--set {text!r}: the key is empty")
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError as e:
        raise ConfigError(f"--set {key}: cannot parse {raw!r} ({e})") from None
    return key, value


def _sweep_key(key: str) -> str | None:
    """`sweep.seed` and `sweep.algo.actor_lr` name sweep axes; returns the axis name."""
    return key[len("sweep."):] if key.startswith("sweep.") and key != "sweep.axes" else None


def apply_override(raw: dict, key: str, value: Any) -> None:
    """Sets a dotted key in a raw (not yet typed) config mapping."""
    axis = _sweep_key(key)
    if axis is not None:
        raw.setdefault("sweep", {}).setdefault("axes", {})[axis] = value
        return
    parts = key.split(".")
    node = raw
    for p in parts[:-1]:
        child = node.get(p)
        if child is None:
            child = node[p] = {}
        if not isinstance(child, dict):
            raise ConfigError(f"--set {key}: {p} is not a section")
        node = child
    node[parts[-1]] = value


def _normalize_sweep(raw: dict) -> None:
    """Lets YAML write `sweep: {seed: [0, 1]}` as shorthand for `sweep: {axes: {seed: [0, 1]}}`."""
    sweep = raw.get("sweep")
    if isinstance(sweep, Mapping) and "axes" not in sweep:
        raw["sweep"] = {"axes": dict(sweep)}


def load_raw(path: str | None, overrides: list[str] = ()) -> dict:
    raw: dict = {}
    if path is not None:
        try:
            with open(path) as f:
                raw = yaml.safe_load(f) or {}
        except FileNotFoundError:
            raise ConfigError(f"config file {path} does not exist; see configs/ for the shipped ones") from None
        except IsADirectoryError:
            raise ConfigError(f"config file {path} is a folder; name a YAML file in it (configs/ holds the "
                              f"shipped ones), or a run's config.yaml") from None
        except yaml.YAMLError as e:
            raise ConfigError(f"config file {path} is not valid YAML: {e}") from None
        if not isinstance(raw, dict):
            raise ConfigError(f"config file {path} must hold a mapping at the top level")
    _normalize_sweep(raw)
    for text in overrides:
        apply_override(raw, *parse_override(text))
    return raw


def _pallas_tileable(hidden_sizes) -> bool:
    from cmsac_jax import fused_mlp  # imports jax: only for configs that ask for the kernels

    return fused_mlp.supported(hidden_sizes)


def validate(cfg: Config) -> None:
    """Range checks that types alone cannot express."""
    a, t = cfg.algo, cfg.train

    def need(cond: bool, key: str, msg: str) -> None:
        if not cond:
            raise ConfigError(f"{key}: {msg}")

    need(len(a.hidden_sizes) >= 1 and all(h > 0 for h in a.hidden_sizes), "algo.hidden_sizes", "must be a non-empty list of positive integers")
    need(a.network_kernel != "pallas" or _pallas_tileable(a.hidden_sizes),
         "algo.hidden_sizes", f"algo.network_kernel 'pallas' needs powers of two of at least 16 (Triton's tile "
         f"sizes), got {list(a.hidden_sizes)}; choose such sizes or --set algo.network_kernel=xla")
    for k in ("actor_lr", "critic_lr", "alpha_lr", "init_alpha"):
        need(0 < getattr(a, k) < math.inf, f"algo.{k}", f"must be a finite number > 0, got {getattr(a, k)}")
    for k in ("target_entropy", "constraint_reward", "msac_bias"):
        v = getattr(a, k)
        need(v is None or math.isfinite(v), f"algo.{k}", f"must be a finite number, got {v}")
    need(all(math.isfinite(w) for w in a.msac_weights), "algo.msac_weights", f"must be finite numbers, got {list(a.msac_weights)}")
    need(0 < a.gamma < 1, "algo.gamma", f"must be in (0, 1), got {a.gamma}")
    need(0 < a.tau <= 1, "algo.tau", f"must be in (0, 1], got {a.tau}")
    need(a.batch_size > 0, "algo.batch_size", f"must be > 0, got {a.batch_size}")
    need(a.num_init_states > 0, "algo.num_init_states", f"must be > 0, got {a.num_init_states}")
    need(a.constraint_horizon is None or a.constraint_horizon > 0, "algo.constraint_horizon", "must be > 0 or null")
    for k in ("num_envs", "total_env_steps", "updates_per_step", "buffer_capacity", "chunk_iterations",
              "eval_every", "eval_episodes", "checkpoint_every", "keep_checkpoints"):
        need(getattr(t, k) > 0, f"train.{k}", f"must be > 0, got {getattr(t, k)}")
    for k in ("devices", "run_devices"):
        need(getattr(t, k) is None or getattr(t, k) > 0, f"train.{k}", f"must be > 0 or null, got {getattr(t, k)}")
    if t.devices is not None and t.run_devices is not None:
        need(t.devices % t.run_devices == 0, "train.run_devices",
             f"must divide train.devices={t.devices}, got {t.run_devices}")
    need(t.update_unroll > 0 and t.updates_per_step % t.update_unroll == 0, "train.update_unroll",
         f"must be > 0 and divide train.updates_per_step={t.updates_per_step}, got {t.update_unroll}")
    need(t.learning_starts >= 0, "train.learning_starts", f"must be >= 0, got {t.learning_starts}")
    need(t.learning_starts < t.total_env_steps, "train.learning_starts",
         f"must be below train.total_env_steps={t.total_env_steps}, got {t.learning_starts}: the run would end "
         f"before its first update; lower it or train longer")
    need(t.buffer_capacity >= t.num_envs, "train.buffer_capacity",
         f"must hold at least one step of every copy (train.num_envs={t.num_envs}), got {t.buffer_capacity}")
    need(t.buffer_capacity >= a.batch_size, "train.buffer_capacity",
         f"must be at least algo.batch_size={a.batch_size}, got {t.buffer_capacity}")


def _as_list_hint(value: Any) -> str:
    """How to write a list for a value given without brackets (`--set train.eval_trajectories=square`)."""
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        return f"; write [{value}] (in brackets, quoted for the shell)"
    return ""


def build(raw: Mapping, env_params_class: type | None = None) -> Config:
    """Typed, validated Config from a raw mapping. `env_params_class` checks `env.params`."""
    sweep = raw.get("sweep")
    axes = sweep.get("axes") if isinstance(sweep, Mapping) else None
    for axis, values in axes.items() if isinstance(axes, Mapping) else ():
        if not isinstance(values, (list, tuple)):  # a sweep over one value is still a list
            if isinstance(values, str) and "," in values:  # `--set sweep.seed=0,1`: the brackets left out
                fix = f"[{values}] (in brackets, quoted for the shell: --set 'sweep.{axis}=[{values}]')"
            else:
                fix = f"[{values!r}], or set the one value without a sweep ({axis_key(axis)}={values!r})"
            raise ConfigError(f"sweep.{axis}: a sweep axis takes a list of values, got {values!r}; write {fix}")
    if isinstance(axes, Mapping):
        raw = dict(raw, sweep=dict(sweep, axes={a: _typed_or_raw(a, v) for a, v in axes.items()}))
    cfg = from_dict(Config, raw)
    if env_params_class is not None:
        from_dict(env_params_class, cfg.env.params, "env.params")
    validate(cfg)
    return cfg


def axis_key(axis: str) -> str:
    """The config key a sweep axis sets: `seed` is shorthand for `train.seed`."""
    return "train.seed" if axis == "seed" else axis


def typed_axis(axis: str, values: Any) -> list:
    """An axis's values typed as the key they set (YAML reads `1e-3` as a string), so sweep.json
    and the run folders record numbers. A key that is not a config field is left as it is."""
    section, _, name = axis_key(axis).partition(".")
    cls = typing.get_type_hints(Config).get(section)
    hints = typing.get_type_hints(cls) if dataclasses.is_dataclass(cls) else {}
    if name not in hints:
        return list(values)
    return [convert(hints[name], v, f"sweep.{axis}[{i}]") for i, v in enumerate(values)]


def _typed_or_raw(axis: str, values: Any) -> list:
    # A value of the wrong type is refused by sweep_grid.check_sweep, after it refuses a key that
    # cannot be swept at all (which is the first thing to fix).
    try:
        return typed_axis(axis, values)
    except ConfigError:
        return list(values)


def load(path: str | None, overrides: list[str] = (), env_params_class: type | None = None) -> Config:
    return build(load_raw(path, overrides), env_params_class)


def dump(cfg: Config) -> str:
    return yaml.safe_dump(to_dict(cfg), sort_keys=False)
