"""The XLA flags that train.py, evaluate.py and the benchmarks run under (cmsac_jax/gpu_graphs.py)."""

import os
import subprocess
import sys

from conftest import ROOT
from cmsac_jax import gpu_graphs

CONCURRENT = "--xla_gpu_command_buffer_scheduling_mode=CONCURRENT"
ALL = [*gpu_graphs.PROGRAM_FLAGS, *gpu_graphs.FLAGS]
NO_MERGER = "--xla_gpu_dot_merger_threshold_mb=0"


def test_the_graphs_and_the_dot_merger_off_are_added_to_empty_xla_flags():
    assert gpu_graphs.merged_flags("").split() == ALL
    assert NO_MERGER in ALL and CONCURRENT in ALL and len(ALL) == 4


def test_a_flag_the_user_set_keeps_its_value_and_the_others_are_added():
    user = "--xla_gpu_command_buffer_scheduling_mode=SERIALIZE --xla_dump_to=/tmp/d"
    merged = gpu_graphs.merged_flags(user).split()
    assert merged[:2] == user.split()
    assert CONCURRENT not in merged
    assert gpu_graphs.FLAGS[0] in merged and gpu_graphs.FLAGS[1] in merged and NO_MERGER in merged
    assert len(merged) == 5


def test_the_user_can_put_the_dot_merger_back():
    merged = gpu_graphs.merged_flags("--xla_gpu_dot_merger_threshold_mb=32").split()
    assert merged == ["--xla_gpu_dot_merger_threshold_mb=32", *gpu_graphs.FLAGS]


def test_off_leaves_out_the_graphs_but_not_the_dot_merger_setting():
    """CMSAC_GPU_GRAPHS=off is for the profiler, which sees each kernel only without the graphs:
    the program it profiles is still the one that trains."""
    for setting in ("off", "OFF", "0"):
        assert gpu_graphs.merged_flags("", setting) == NO_MERGER
        merged = gpu_graphs.merged_flags("--xla_dump_to=/tmp/d", setting)
        assert merged.split() == ["--xla_dump_to=/tmp/d", NO_MERGER]
    assert gpu_graphs.merged_flags("", "on").split() == ALL


def test_a_flagfile_is_left_alone():
    """XLA reads a value that does not start with '-' as the path of a file of flags."""
    assert gpu_graphs.merged_flags("/etc/xla_flags.txt") == "/etc/xla_flags.txt"


def test_enable_sets_the_flags_and_off_leaves_out_the_graphs(monkeypatch):
    monkeypatch.setenv("XLA_FLAGS", "")  # recorded, so the test's own value is undone afterwards
    monkeypatch.delenv("XLA_FLAGS")
    monkeypatch.setenv(gpu_graphs.ENV_VAR, "off")
    assert gpu_graphs.enable() == NO_MERGER
    assert os.environ["XLA_FLAGS"] == NO_MERGER
    monkeypatch.delenv("XLA_FLAGS")
    monkeypatch.delenv(gpu_graphs.ENV_VAR)
    assert gpu_graphs.enable().split() == ALL
    assert os.environ["XLA_FLAGS"].split() == ALL


def test_a_process_with_the_flags_computes_on_the_cpu():
    """XLA aborts a process at its first computation if XLA_FLAGS holds a flag it does not know;
    the GPU flags are known (and ignored) on a CPU."""
    env = {k: v for k, v in os.environ.items() if k not in ("XLA_FLAGS", gpu_graphs.ENV_VAR)}
    code = ("from cmsac_jax import gpu_graphs; import os, jax, jax.numpy as jnp; gpu_graphs.enable(); "
            "print(float(jax.jit(lambda x: jnp.sin(x).sum())(jnp.ones(3)))); print(os.environ['XLA_FLAGS'])")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    value, flags = proc.stdout.strip().splitlines()[-2:]
    assert abs(float(value) - 3 * 0.8414709848) < 1e-5
    assert flags.split() == ALL


def test_a_flagfile_survives_the_imports_and_is_read(tmp_path):
    """With XLA_FLAGS naming a file of flags, neither envs (its CPU flag) nor gpu_graphs adds to
    it, and XLA reads the file: here a forced device count that the process then sees."""
    flagfile = tmp_path / "flags.txt"
    flagfile.write_text("--xla_force_host_platform_device_count=3\n")
    env = {k: v for k, v in os.environ.items() if k != gpu_graphs.ENV_VAR}
    env["XLA_FLAGS"] = str(flagfile)
    code = ("import os; import envs; from cmsac_jax import gpu_graphs; gpu_graphs.enable(); import jax; "
            "print(os.environ['XLA_FLAGS']); print(len(jax.devices('cpu')))")  # the CPU's, on a GPU machine too
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    flags, count = proc.stdout.strip().splitlines()[-2:]
    assert flags == str(flagfile) and count == "3"
