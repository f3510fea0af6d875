#!/usr/bin/env bash
# Reproduces benchmarks/results/ (see benchmarks/RESULTS.md): the default configuration on
# every suite with 300 s a run, and the baselines on the smaller tasks with 120 s a run, the
# two at once (one core each), then one merged table and the plots.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-benchmarks/results}
tmp=$(mktemp -d)
va2pddl bench cases grid corridor corridor-solvable --planners default \
    --timeout 300 --out "$tmp/default" &
va2pddl bench cases grid corridor corridor-solvable --planners naive,enhsp-opt,symk,greedy \
    --max-size 15 --timeout 120 --out "$tmp/baselines" &
wait
python3 benchmarks/merge.py "$out" "$tmp/default" "$tmp/baselines"
