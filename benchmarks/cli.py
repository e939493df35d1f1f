"""The benchmarks' command lines: the script's docstring as its --help, and every option's default
shown (several default to the paper config or GPU-sized batches). No jax import, so that a
script can parse its arguments and set XLA's flags before jax starts."""

from __future__ import annotations

import argparse


class _Parser(argparse.ArgumentParser):
    def add_argument(self, *args, **kwargs):
        if kwargs.get("help") is None and args and args[0].startswith("-"):
            kwargs["help"] = "(default: %(default)s)"  # argparse shows no default for an option without help
        return super().add_argument(*args, **kwargs)


class _Formatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The docstring's own line breaks, and `(default: ...)` after every option's help (but not
    `(default: None)` after a help that says what happens without the option)."""

    def _get_help_string(self, action):
        if action.default is None and action.help and "%(default)" not in action.help:
            return action.help
        return super()._get_help_string(action)


def parser(doc: str | None) -> argparse.ArgumentParser:
    return _Parser(description=doc, formatter_class=_Formatter)
