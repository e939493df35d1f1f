"""Session 28: where a warm train.py start goes on this CPU. Runs train.py (argv: run folder, then
train.py's own flags) with the runner's programs lowered and compiled one after the other instead
of in threads, printing each program's lowering (tracing) and compile-or-cache-load seconds."""
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, ROOT)
from cmsac_jax import runner  # noqa: E402


def one_by_one(programs):
    t0, out = time.perf_counter(), {}
    for name, (f, args) in programs.items():
        t = time.perf_counter()
        lowered = f.lower(*args)
        t1 = time.perf_counter()
        out[name] = lowered.compile()
        print(f"  {name}: lower {t1 - t:.2f} s, compile or cache load {time.perf_counter() - t1:.2f} s", file=sys.stderr)
    return out, time.perf_counter() - t0


runner.compile_programs = one_by_one
import train  # noqa: E402

sys.exit(train.main(["--out", sys.argv[1], *sys.argv[2:]]))
