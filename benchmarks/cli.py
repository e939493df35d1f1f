"""The benchmarks' command lines: the script's docstring as its --help, and every option's default
shown (several default to the paper config or GPU-sized batches). No jax import, so that a
script can parse its arguments and set XLA's flags before jax starts."""

from __future__ import annotations

import argparse


# The options that most scripts share, and what they mean in every one of them.
COMMON_HELP = {
    "--config": "the run config whose sizes are measured (a YAML file under configs/)",
    "--set": "a config override KEY=VALUE, e.g. train.num_envs=1024 (repeatable)",
    "--out": "also write the results as JSON to this file (default: print only)",
}


class _Parser(argparse.ArgumentParser):
    def add_argument(self, *args, **kwargs):
        if kwargs.get("help") is None and args and args[0].startswith("-"):
            # argparse shows no default for an option without help
            kwargs["help"] = COMMON_HELP.get(args[0], "(default: %(default)s)")
        if args and args[0] == "--set":
            kwargs.setdefault("metavar", "KEY=VALUE")
        return super().add_argument(*args, **kwargs)


class _Formatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The docstring's own line breaks, and `(default: ...)` after every option's help (but not
    `(default: None)` or `(default: [])` after a help that says what happens without the option)."""

    def _get_help_string(self, action):
        if action.default in (None, []) and action.help and "%(default)" not in action.help:
            return action.help
        return super()._get_help_string(action)


def parser(doc: str | None) -> argparse.ArgumentParser:
    return _Parser(description=doc, formatter_class=_Formatter)
