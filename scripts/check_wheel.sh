#!/usr/bin/env bash
# Build the wheel and the sdist, check them with twine, install the wheel into a fresh
# virtual environment (not the checkout's), and explain a template that the wheel ships,
# from a folder outside the checkout. Run with the checkout's .venv active.
set -euo pipefail
cd "$(dirname "$0")/.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python -m build -q --outdir "$work/dist" . >/dev/null
python -m twine check --strict "$work"/dist/*
python -m venv "$work/env"
"$work/env/bin/python" -m pip install -q --disable-pip-version-check "$work"/dist/*.whl
cd "$work"
rooms="$("$work/env/bin/va2pddl" templates --path)/rooms"
case "$rooms" in "$work"/env/*) ;; *) echo "templates not in the wheel: $rooms" >&2; exit 1 ;; esac
"$work/env/bin/va2pddl" explain "$rooms/domain.va" "$rooms/case2.va" --format json > explain.json
"$work/env/bin/python" -c "import json; d = json.load(open('explain.json')); \
assert d['status'] == 'layout' and d['confirmed'], d['status']; print('wheel: explained', d['status'])"
