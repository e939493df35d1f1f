# session 14, this CPU: the README's test command with an empty compilation cache (as a fresh clone's CI has), the
# slowest tests listed; run in the working tree. suite_cold_before_output.txt: at the session's start (926132a),
# suite_cold_output.txt: at 4ca8362 (one evaluation program per run). The first run also had -x.
rm -rf /tmp/cold && time MUJOCO_GL=egl JAX_COMPILATION_CACHE_DIR=/tmp/cold python -m pytest -q -p no:cacheprovider --durations=40
