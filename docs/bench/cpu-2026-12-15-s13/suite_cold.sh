# session 13, this CPU: the README's test command with an empty compilation cache (the tests otherwise keep their
# compiled programs in .pytest_cache/jax), with the slowest tests listed; run in the working tree at ea3a461
# (631d244's code). A fresh clone's `bash .ci/run` is the other figure (pytest's own summary line).
rm -rf /tmp/cold && time MUJOCO_GL=egl JAX_COMPILATION_CACHE_DIR=/tmp/cold python -m pytest -q -p no:cacheprovider --durations=60
