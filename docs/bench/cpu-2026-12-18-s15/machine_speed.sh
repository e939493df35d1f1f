# session 15: how fast this 2-core machine ran today, against the figures earlier sessions
# measured with the same command (8,362 full env steps/s at batch 64, docs/performance.md, "Env").
python benchmarks/env_throughput.py --batch-sizes 64 --steps 100
