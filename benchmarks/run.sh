#!/usr/bin/env bash
# Reproduces benchmarks/results/ (see benchmarks/RESULTS.md). Two runs at a time, one core
# each: the default on every suite with 300 s a run beside the baselines on the tasks up to
# 15 rooms with 120 s a run; then naive with pruning on the small corridors beside greedy
# (no pruning) on three larger corridors; then one merged table and the plots. About 45
# minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-benchmarks/results}
tmp=$(mktemp -d)
all="cases grid corridor corridor-solvable"
va2pddl bench $all --planners default --timeout 300 --out "$tmp/default" &
va2pddl bench $all --planners naive,enhsp-opt,symk,greedy --max-size 15 --timeout 120 \
    --out "$tmp/baselines" &
wait
va2pddl bench corridor --max-size 15 --planners naive-pruned --timeout 120 \
    --out "$tmp/naive-pruned" &
va2pddl bench corridor --task corridor-50 --task corridor-100 --task corridor-200 \
    --planners greedy --timeout 300 --out "$tmp/greedy" &
wait
python3 benchmarks/merge.py "$out" "$tmp"/{default,baselines,naive-pruned,greedy}
# (the committed default rows up to 200 rooms are from a second default run, alone, after a
# fix to validation; `--max-size 200 --planners default` and a merge reproduce it)
