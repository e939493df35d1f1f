#!/bin/bash
# Session 26: the XLA compiles over 0.5 s of each test, in pytest -v order, with an empty compilation cache
# (JAX_LOG_COMPILES). Run from anywhere: bash docs/bench/cpu-2026-12-20-s26/compile_log.sh tests/test_ik.py ...
# (compile_log.txt: the files named there, at ed8de9a, on this 2-core CPU).
rm -rf /tmp/jc_lc
cd "$(dirname "$0")/../../.." && PYTHONUNBUFFERED=1 JAX_COMPILATION_CACHE_DIR=/tmp/jc_lc JAX_LOG_COMPILES=1 timeout 1500 python3 -m pytest -p no:cacheprovider -p no:logging -v -s "$@" 2>&1 | python3 -c '
import re, sys
for line in sys.stdin:
    m = re.search(r"(tests/\S+::\S+)", line)
    if m and ("PASSED" in line or "FAILED" in line or "ERROR" in line or line.startswith("tests/")):
        print(m.group(1), "PASSED" if "PASSED" in line else ("FAILED" if "FAILED" in line else ""))
    m = re.search(r"Finished XLA compilation of (\S+) in ([0-9.e-]+) sec", line)
    if m and float(m.group(2)) > 0.5:
        print("    ", m.group(1), round(float(m.group(2)), 1))
    if re.search(r"passed|failed", line) and "==" in line: print(line.strip())
'
