# session 26: session 21's unseen.sh, its output (unseen.txt, both runs' metrics and summaries) in this
# folder. unseen.txt is of 29d9384, the one-rollout evaluation, reverted later: to run that code again,
# check out 29d9384 first (on later code the script measures the two-rollout evaluation).
bash docs/bench/cpu-2026-12-18-s21/unseen.sh docs/bench/cpu-2026-12-20-s26
