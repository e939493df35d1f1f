"""One variant of the training chunk at the paper config: train.overlap_updates=<argv[1]>.

Prints the compiled program's count of async ops on a second stream (the overlap's call, if XLA
kept it), then times chunks after the compiling one; writes <argv[2]> (JSON).
  python docs/bench/gpu-2026-12-24-s46/calls/overlap.py true OUT.json
"""
import json
import os
import re
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "../../../../benchmarks"))
import jax  # noqa: E402

from common import machine, trainer_for  # noqa: E402

overlap, out = sys.argv[1], sys.argv[2]
cfg, env, trainer, hp = trainer_for("configs/paper_ellipse_cmsac.yaml", [f"train.overlap_updates={overlap}"])
state = trainer.init(jax.random.PRNGKey(0), hp)
t = time.perf_counter()
compiled = trainer.run_chunk.lower(state).compile()
compile_s = time.perf_counter() - t
text = compiled.as_text()
ops = {name: len(re.findall(name, text)) for name in ("async-start", "call-start", "_xla_stream_annotation",
                                                      "operation_queue_id")}
state, m = compiled(state)
jax.block_until_ready(m)
times = []
for _ in range(4):
    t = time.perf_counter()
    state, m = compiled(state)
    jax.block_until_ready(m)
    times.append(time.perf_counter() - t)
row = {"overlap_updates": overlap, "compile_s": compile_s, "chunk_s": times, "best_chunk_s": min(times),
       "iteration_ms": 1e3 * min(times) / cfg.train.chunk_iterations, "hlo_counts": ops,
       "loss_critic": float(m["loss/critic"]), "machine": machine()}
print(json.dumps(row, indent=1))
json.dump(row, open(out, "w"), indent=1)
