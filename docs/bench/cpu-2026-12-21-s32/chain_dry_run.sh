# Session 32: calls/chain.sh (session 12's prepared GPU call) run on this CPU against the current
# code, to check that every command in it still takes its arguments (no figures: the update rows
# are cut off by T before they time anything on a CPU, and the paper run by L). The wheels'
# install line is dropped (they are for the GPU machine's Python); bench_base/ must exist (the
# header of chain.sh says how to make it). Run from the repository root:
#   bash docs/bench/cpu-2026-12-21-s32/chain_dry_run.sh > chain_dry_run.txt 2>&1
set -u
sed '/pip install/d' docs/bench/gpu-2026-12-15-s12/calls/chain.sh > /tmp/chain_cpu.sh
rm -rf /tmp/r /tmp/paper0 /tmp/chainout && mkdir -p /tmp/chainout
OUT=/tmp/chainout L=640 PAPER=1 T=45 XLA_FLAGS=--xla_backend_optimization_level=1 bash /tmp/chain_cpu.sh
echo "rc $?"; echo "== what came back:"; ls /tmp/chainout; ls /tmp/r
echo "== error lines in the logs (none expected):"; grep -il "error" /tmp/r/*.log /tmp/r/*.txt || echo none
cat /tmp/r/paper0_timeline.txt
