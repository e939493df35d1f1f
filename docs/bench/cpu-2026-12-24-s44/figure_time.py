"""Session 44: the time of one learning-curve figure (4 panels, PNG and PDF) on this CPU, for the code
on PYTHONPATH. Run it for two trees in one sitting, e.g. session 43's last code and this session's:

    git worktree add /tmp/before d90f5a0
    for tree in /tmp/before $PWD; do PYTHONPATH=$tree python3 docs/bench/cpu-2026-12-24-s44/figure_time.py; done
"""
import os
import tempfile
import time

import numpy as np

from cmsac_jax.runner import plot_learning_curves

rows = [{"env_steps": s, "eval/env_steps": s, "eval/return_phase0": np.tanh(s / 5e5), "eval/return_phase1": s / 4e6,
         "eval/square/return_phase1": s / 5e6, "eval/triangle/return_phase1": s / 6e6, "J/phase0": s / 2e6,
         "J/phase1": s / 3e6, "threshold/phase0": 0.8, "phase_fraction/phase0": 0.5, "phase_fraction/phase1": 0.5}
        for s in range(0, 2_000_001, 100_000)]
with tempfile.TemporaryDirectory() as out:
    plot_learning_curves({"run": rows}, os.path.join(out, "warm.png"), ("lift", "target"))  # imports, fonts
    t = time.perf_counter()
    for i in range(5):
        plot_learning_curves({"run": rows}, os.path.join(out, f"c{i}.png"), ("lift", "target"),
                             trained_on={"run": "ellipse"})
    print(f"{os.environ.get('PYTHONPATH', '')}: {(time.perf_counter() - t) / 5:.2f} s per figure")
