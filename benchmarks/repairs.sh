#!/usr/bin/env bash
# Reproduces benchmarks/repairs/ (see benchmarks/RESULTS.md, "Repairs checked by a
# planner"): the flaw set of flaws.sh (seed 0, 1 kept of at most 6 tried per task and flaw
# type, each proved unsolvable by lama+blind within 30 s), then `va2pddl bench` with the
# default configuration and with `no-repairs` (the same with --repairs 0) in one run (60 s
# a run, two runs at a time), then the repair tables; then the flawed templates, each with
# and without the repair search, and `--all` against K* (needs `pip install kstar-planner`).
# The variants are made from others' files, so they stay in a temporary folder; only the
# figures are kept. About 45 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-benchmarks/repairs}
shared=${SHARED:-../shared/benchmarks}
tmp=$(mktemp -d)
va2pddl flaws "$shared/solvable" -o "$tmp/set" --seed 0 --per-task 1 --tries 6 --timeout 30
va2pddl bench "$tmp/set" --planners default,no-repairs --timeout 60 --jobs 2 --out "$tmp/bench"
mkdir -p "$out"
cp "$tmp/set/flaws.json" "$tmp/bench/results.json" "$tmp/bench/results.csv" "$out/"
# no path of this machine in the committed files
sed -i "s#$tmp/##g" "$out"/results.json "$out"/results.csv
python3 benchmarks/repairs_table.py "$out" > "$out/table.md"
python3 benchmarks/repairs_templates.py --out "$out/templates.json"
python3 benchmarks/alternatives.py --out "$out/alternatives.json"
