"""Session-wide settings. Compilation dominates the suite's time on a 2-core CPU, so compiled
programs are cached on disk: the train.py subprocesses and later tests reuse them, and on a
machine with no GPU the CPU backend's LLVM runs at -O1 (XLA_FLAGS, inherited by the
subprocesses): less compile time for the suite's small programs, which run a little slower
(docs/bench/cpu-2026-12-20-s24/). -O0 saves more but miscompiles the vmapped sweep program on
XLA:CPU (jaxlib 0.10.2: runs past the first of a sweep diverge, then NaN; test_sweep fails). A
user's XLA_FLAGS naming the flag, or a flags file (a value not starting with '-'), is left as it is."""

import os
import shutil

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", os.path.join(ROOT, ".pytest_cache", "jax"))
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "1")
# imageio-ffmpeg otherwise starts ffmpeg through a preexec_fn, a fork of this multithreaded (JAX)
# process that can hang; evaluate.py sets the same in its own process
os.environ.setdefault("IMAGEIO_FFMPEG_NO_PREVENT_SIGINT", "1")
if shutil.which("nvidia-smi") is None:
    from cmsac_jax.gpu_graphs import add_flags

    os.environ["XLA_FLAGS"] = add_flags(os.environ.get("XLA_FLAGS", ""), ["--xla_backend_optimization_level=1"])

import subprocess
import sys

import pytest


def run_cli(*args, env=None, check=False, timeout=600):
    """Runs a repo command (train.py / evaluate.py) as a user would, returning the process.

    Without PYTHONUNBUFFERED (which some shells export): unbuffered, each print to stderr is two
    writes, its text and then its newline, and a background thread's line (orbax, tensorstore,
    XLA) can land between them and break the line a test looks for; line-buffered, one write."""
    full_env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"} | (env or {})
    proc = subprocess.run([sys.executable, *args], cwd=ROOT, env=full_env, capture_output=True, text=True,
                          timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"{args} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory):
    """One `python train.py --config configs/smoke.yaml` run, shared by the train and evaluate tests."""
    out = tmp_path_factory.mktemp("runs") / "smoke"
    proc = run_cli("train.py", "--config", "configs/smoke.yaml", "--out", str(out), "--no-progress", check=True)
    return out, proc


@pytest.fixture
def saved_figures(monkeypatch):
    """The figures that the code under test saves, in order: drawn (and so laid out) as saving
    draws them, but written nowhere, and no PDF either (whose 72 dpi drawing would leave the texts'
    extents in other units than the legends'). Closing a figure keeps what its drawing placed."""
    import matplotlib.backend_bases
    import matplotlib.figure

    figures = []
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda fig, *a, **k: (fig.canvas.draw(), figures.append(fig)))
    monkeypatch.setattr(matplotlib.backend_bases.FigureCanvasBase, "print_figure", lambda *a, **k: None)
    return figures
