"""Train C-MSAC or MSAC on an MJX environment.

    python train.py [--config configs/X.yaml] [--set key=value ...] [--out runs/NAME] [--resume]

Plain `python train.py` runs configs/default.yaml, sized for a laptop CPU. A config with a
`sweep:` section trains every grid point in one compiled program.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

DEFAULT_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs", "default.yaml")

# Report names the paper uses, over the tray env's per-step metrics (normalized by T).
TRAY_ALIASES = {
    "eval/target_reward": "eval/r_target",
    "eval/lift_reward": "eval/r_lift",
    "eval/on_target_ratio": "eval/on_target",
}
# The tray env's weights of its own r_msac (its brax reward, logged as eval/r_msac): fixed at the
# paper's for a run, since one program trains a whole sweep over algo.msac_weights against one env.
LOGGED_ONLY = ("msac_lift_weight", "msac_target_weight", "msac_time_weight")


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default=None, help="YAML config (default: configs/default.yaml, or the run's own with --resume)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override any config key, e.g. --set train.num_envs=128 --set sweep.seed=[0,1,2]")
    p.add_argument("--out", default=None, help="run folder (default: runs/<config name>-<time>)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its latest checkpoint")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def load_config(args):
    """The typed config, validated before anything is compiled (imports stay light until then)."""
    import envs
    from cmsac_jax import config as config_lib

    path = args.config
    if args.resume:
        if args.out is None:
            raise config_lib.ConfigError("--resume needs --out: the run folder to continue")
        from cmsac_jax.run_dir import check_not_sweep_part, prepare_run_dir

        prepare_run_dir(args.out, True)  # names a missing folder or a file before anything is read from it
        check_not_sweep_part(args.out)
        if path is None:
            path = os.path.join(args.out, "config.yaml")
    elif path is None:
        path = DEFAULT_CONFIG
    raw = config_lib.load_raw(path, args.set)
    name = (raw.get("env") or {}).get("name", config_lib.EnvConfig.name)
    try:
        params_class = envs.config_class(name)
    except ValueError as e:
        raise config_lib.ConfigError(f"env.name: {e}") from None
    cfg = config_lib.build(raw, params_class)
    logged = [k for k in LOGGED_ONLY if k in cfg.env.params]
    if logged:
        raise config_lib.ConfigError(
            f"env.params.{logged[0]}: weighs only the env's own r_msac, logged as eval/r_msac (the paper's MSAC "
            f"reward, one yardstick for every run); the reward an MSAC run trains on is algo.msac_weights "
            f"(one weight per phase: {', '.join(envs.phase_names(name))}) and algo.msac_bias: set those instead")
    if cfg.env.trajectory not in envs.TRAJECTORIES:
        raise config_lib.ConfigError(
            f"env.trajectory: {cfg.env.trajectory!r} is not a trajectory; choose one of {', '.join(envs.TRAJECTORIES)}"
        )
    extra = cfg.train.eval_trajectories
    for t in extra:
        if t not in envs.TRAJECTORIES:
            raise config_lib.ConfigError(
                f"train.eval_trajectories: {t!r} is not a trajectory; choose from {', '.join(envs.TRAJECTORIES)}")
        if t == cfg.env.trajectory:
            raise config_lib.ConfigError(
                f"train.eval_trajectories: {t!r} is the training path, evaluated as eval/... already; drop it")
    if len(set(extra)) != len(extra):
        raise config_lib.ConfigError(f"train.eval_trajectories: {list(extra)} names a path twice; name each once")
    return cfg, path


def check_msac_weights(cfg, points) -> None:
    """An MSAC run weighs every phase's reward: one weight per phase of the env (each grid point's own)."""
    import envs
    from cmsac_jax import config as config_lib

    phases = envs.phase_names(cfg.env.name)
    for settings, c in points or [({}, cfg)]:
        n = len(c.algo.msac_weights)
        if c.algo.name == "msac" and n != len(phases):
            where = "sweep.algo.msac_weights" if "algo.msac_weights" in settings else "algo.msac_weights"
            raise config_lib.ConfigError(
                f"{where}: {list(c.algo.msac_weights)} has {n} weights but {cfg.env.name} has {len(phases)} phases "
                f"({', '.join(phases)}); give one weight per phase (the default is the paper's [0.85, 0.16])")


def trainer_factory(cfg):
    """make_trainer, evaluating on train.eval_trajectories too (eval/<path>/...) when it names any."""
    import envs
    from cmsac_jax.training import make_trainer

    if not cfg.train.eval_trajectories:
        return make_trainer
    names = tuple(cfg.train.eval_trajectories)
    variants = (envs.from_config(cfg.env, names), names)
    return lambda run_cfg, run_env: make_trainer(run_cfg, run_env, eval_variants=variants)


def stopped_note(out: str | None, by: str = "Ctrl-C") -> str:
    """What a Ctrl-C or SIGTERM (by) leaves: the --resume command, and whether it goes on from a checkpoint."""
    if out is None or not os.path.isfile(os.path.join(out, "config.yaml")):
        return f"stopped ({by}) before the run folder was written"
    # a sweep of several programs (an algo.name axis) keeps each program's checkpoints in program-*/
    dirs = [out] + [os.path.join(out, d) for d in sorted(os.listdir(out)) if d.startswith("program-")]
    ckpts = [os.path.join(d, "checkpoints") for d in dirs]
    saved = any(os.path.isdir(c) and any(name.isdigit() for name in os.listdir(c)) for c in ckpts)
    return (f"stopped ({by}); python train.py --out {out} --resume goes on from "
            f"{'its latest checkpoint' if saved else 'the start (no checkpoint was saved yet)'}")


def main(argv=None) -> int:
    args = parse_args(argv)
    from cmsac_jax import interrupts

    interrupts.stop_on_sigterm()  # a SIGTERM stops the run between chunks, as Ctrl-C: the resume is named
    from cmsac_jax import gpu_graphs

    gpu_graphs.enable()  # before jax starts its backend: XLA reads the flags then
    from cmsac_jax import config as config_lib
    from cmsac_jax.run_dir import CheckpointError, RunError

    out = None
    try:
        cfg, path = load_config(args)
        out = args.out or os.path.join("runs", f"{os.path.splitext(os.path.basename(path))[0]}-{time.strftime('%Y%m%d-%H%M%S')}")
        from cmsac_jax.sweep_grid import grid, programs, root_config

        points = grid(cfg) if cfg.sweep.axes else None  # refuses an axis that cannot be swept
        check_msac_weights(cfg, points)
        # Refuse an existing folder before importing (let alone compiling) anything heavy.
        from cmsac_jax.run_dir import check_outside_runs, check_resume_config, length_note, prepare_run_dir

        if not args.resume:
            check_outside_runs(out)
        prepare_run_dir(out, args.resume)
        if args.resume:  # a changed learner or env would not take effect
            check_resume_config(out, cfg if points is None else root_config(cfg, programs(cfg, points)))
        from cmsac_jax import compile_cache
        from cmsac_jax import sweep as sweep_lib
        from cmsac_jax.runner import train_run

        compile_cache.enable()
        import envs

        env = envs.from_config(cfg.env)
        from cmsac_jax.training import Hyperparams

        make_trainer = trainer_factory(cfg)
        interrupts.raise_if_stopped()  # a SIGTERM during the imports: before the run folder is written

        if points is not None:
            algos = sorted({c.algo.name for _, c in points})
            what = f"a sweep of {len(points)} runs of {' and '.join(algos)}"
        else:
            what = cfg.algo.name
        print(f"training {what} on {cfg.env.name}/{cfg.env.trajectory} into {out}", file=sys.stderr)
        note = length_note(cfg)
        if note:
            print(note, file=sys.stderr)
        if points is not None:
            result = sweep_lib.train_sweep(cfg, env, out, make_trainer, Hyperparams.from_config,
                                           resume=args.resume, aliases=TRAY_ALIASES, progress=not args.no_progress)
        else:
            result = train_run(cfg, env, out, make_trainer, Hyperparams.from_config, resume=args.resume,
                               aliases=TRAY_ALIASES, progress=not args.no_progress)
    except (config_lib.ConfigError, RunError, CheckpointError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # the runner has closed its checkpointers, each save in flight finished or dropped
        print("\n" + stopped_note(out, interrupts.stop_signal()), file=sys.stderr)
        return interrupts.exit_status()
    final = result.summary.get("final", {})
    paths = [f"eval/{t}/target_reward" for t in cfg.train.eval_trajectories]
    shown = {k: final[k] for k in sorted(final) if k in TRAY_ALIASES or k.startswith("eval/return")}
    shown |= {k: final[k] for k in paths if k in final}
    sweep = result.summary.get("sweep")
    where = f"{out} (best of {sweep['num_runs']} by {sweep['sorted_by']}: {sweep['runs'][0]['run']})" if sweep else out
    print(f"done: {where}  " + "  ".join(f"{k}={v:.4g}" for k, v in shown.items() if v is not None))
    best = result.summary.get("best")
    if best:  # a single run's (a sweep's runs each name theirs in their summary.json)
        print(f"best: {best['metric']}={best['value']:.4g} at env step {best['env_steps']} "
              f"({os.path.join(out, 'best')}; evaluate it with --step best)")
    return 0


if __name__ == "__main__":
    status = main()
    from cmsac_jax import interrupts

    interrupts.exit(status)  # at once after a stop during the compile, whose threads Python would wait for
