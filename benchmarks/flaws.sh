#!/usr/bin/env bash
# Reproduces benchmarks/flaws/ (see benchmarks/RESULTS.md, "Flaws with a known cause"):
# the flaw set from ../shared/benchmarks/solvable (seed 0, 1 kept of at most 6 tried per
# task and flaw type, each proved unsolvable by lama+blind within 30 s), the default
# configuration on every variant (60 s a run, one run at a time: stage 0 and, where
# up-symk is installed, the stages after it run two planner processes), how many of the
# causes each report lists are real, whether each report's causes together are enough (and
# which of them are needed), and where the relaxed model decides stage 1. Each run's report
# is kept in reports/default/set/..., as `explain` prints it.
# The variants are made from others' files, so they stay in a temporary folder; only the
# figures are kept.
# About 35 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-benchmarks/flaws}
shared=${SHARED:-../shared/benchmarks}
tmp=$(mktemp -d)
va2pddl flaws "$shared/solvable" -o "$tmp/set" --seed 0 --per-task 1 --tries 6 --timeout 30
va2pddl bench "$tmp/set" --planners default --timeout 60 --jobs 1 --out "$tmp/bench"
python3 benchmarks/precision.py "$tmp/bench" --timeout 30
python3 benchmarks/together.py "$tmp/bench" --timeout 30
mkdir -p "$out/relaxed_stage1"
python3 benchmarks/relaxed_stage1.py "$tmp/set" --out "$out/relaxed_stage1/tasks.json"
cp "$tmp/set/flaws.json" "$out/"
for f in results.json results.csv precision.json together.json time_vs_size.png accuracy.png; do
    cp "$tmp/bench/$f" "$out/"
done
rm -rf "$out/reports" && cp -r "$tmp/bench/reports" "$out/"
# no path of this machine in the committed files
sed -i "s#$tmp/##g" "$out"/results.json "$out"/results.csv "$out"/precision.json "$out"/together.json
find "$out/reports" -name '*.txt' -exec sed -i "s#$tmp/##g" {} +
python3 benchmarks/flaws_table.py "$out"
