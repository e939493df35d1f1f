"""Session 36: eval_sweeps.sh's figures again, from its eval.json and the sweeps' metrics, with
evaluate.py's plots as of 4997bbe (a sweep's runs drawn as their group); the evaluation ran
before that change, and its numbers do not depend on the plots.

  python docs/bench/cpu-2026-12-21-s36/replot.py [EVAL_DIR] [OUT]   (default: eval/ and eval/ here)
"""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", ".."))
import evaluate  # noqa: E402
from cmsac_jax.runner import read_metrics  # noqa: E402

src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "eval")
out = sys.argv[2] if len(sys.argv) > 2 else src
sweeps = os.path.join(here, "..", "gpu-2026-12-21-s36", "sweeps")
result = json.load(open(os.path.join(src, "eval.json")))
metrics = {name: read_metrics(os.path.join(sweeps, name, "metrics.jsonl")) for name in result["runs"]}
os.makedirs(out, exist_ok=True)
print("\n".join(evaluate.plot_results(result, metrics, out, ("lift", "target"))))
