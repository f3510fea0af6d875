"""Whether the causes a report lists, taken together, are enough: on a bench run of flawed
tasks (`va2pddl flaws`, then `va2pddl bench DIR --out OUT`).

    python3 benchmarks/together.py OUT [--timeout S] [--max-causes K]

precision.py asks of each cause alone whether fixing it lets the task be planned (issue
10, section 5); a lack of action whose plan needs three virtual steps lists three causes,
none of them enough alone. Here each run's ground causes are fixed at once (its static
atoms added to the initial state, the one ground virtual action of each other literal
allowed and every other virtual action off), and the run counts as `enough` when the
task then has a plan, `not enough` when a proof says it has none, and `open` when it
lists no ground cause or the call ends without an answer. Writes OUT/together.json and
prints the figures per flaw type.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from precision import together

from va2pddl import api


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="the folder of a bench run on flawed tasks")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds a check")
    ap.add_argument("--max-causes", type=int, default=8, help="causes taken a run")
    args = ap.parse_args()
    rows = json.loads((args.out / "results.json").read_text(encoding="utf-8"))
    suite = {t["name"]: t for t in json.loads((args.out / "suite.json").read_text("utf-8"))}
    runs: dict[str, dict] = {}
    for row in rows:
        if not row["flaw"] or not row["causes"]:
            continue
        t = suite[row["task"]]
        task = api.load(t["domain"], t["problem"])
        verdict = together(task, row["causes"][: args.max_causes], args.timeout)
        runs[f"{row['task']} {row['config']}"] = {"flaw": row["flaw"], "together": verdict}
        print(row["task"], verdict, flush=True)
    flaws = [*dict.fromkeys(v["flaw"] for v in runs.values()), "all"]
    summary = {
        f: dict(Counter(v["together"] for v in runs.values() if f in ("all", v["flaw"])))
        for f in flaws
    }
    out = {"command": vars(args) | {"out": args.out.name}, "summary": summary, "runs": runs}
    (args.out / "together.json").write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
