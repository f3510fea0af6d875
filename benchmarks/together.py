"""Whether the causes a report lists, taken together, are enough: on a bench run of flawed
tasks (`va2pddl flaws`, then `va2pddl bench DIR --out OUT`).

    python3 benchmarks/together.py OUT [--timeout S] [--max-causes K]

precision.py asks of each cause alone whether fixing it lets the task be planned (issue
10, section 5); a lack of action whose plan needs three virtual steps lists three causes,
none of them enough alone. Here each run's ground causes are fixed at once (its static
atoms added to the initial state, the one ground virtual action of each other literal
allowed and every other virtual action off), and the run counts as `enough` when the
task then has a plan, `not enough` when a proof says it has none, and `open` when it
lists no ground cause or the call ends without an answer. In an `enough` run, each ground
cause is then `needed` when the others without it are not enough (a proof), else `spare`
(precision.needed). Beside OUT/precision.json, a cause is *right* when it is real alone or
needed in an enough run, and the share of right causes among the decided ones is given as
well. Writes OUT/together.json and prints the figures per flaw type.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from precision import needed, together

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
        causes = row["causes"][: args.max_causes]
        verdict = together(task, causes, args.timeout)
        each = needed(task, causes, args.timeout) if verdict == "enough" else {}
        key = f"{row['task']} {row['config']}"
        runs[key] = {"flaw": row["flaw"], "together": verdict, "causes": each}
        print(row["task"], verdict, each, flush=True)
    alone = _alone(args.out / "precision.json")
    flaws = [*dict.fromkeys(v["flaw"] for v in runs.values()), "all"]
    summary = {}
    for f in flaws:
        mine = {k: v for k, v in runs.items() if f in ("all", v["flaw"])}
        summary[f] = dict(Counter(v["together"] for v in mine.values()))
        summary[f]["causes"] = dict(Counter(x for v in mine.values() for x in v["causes"].values()))
        if alone is not None:
            summary[f]["right"] = _right({k: alone.get(k, {}) for k in mine}, mine)
    out = {"command": vars(args) | {"out": args.out.name}, "summary": summary, "runs": runs}
    (args.out / "together.json").write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(summary, indent=1))
    return 0


def _alone(path: Path) -> dict[str, dict[str, str]] | None:
    """precision.json's verdict on each cause alone, per run; None where it is missing."""
    if not path.exists():
        return None
    return {k: v["causes"] for k, v in json.loads(path.read_text("utf-8"))["runs"].items()}


def _right(alone: dict[str, dict[str, str]], runs: dict[str, dict]) -> dict:
    """The causes real alone or needed in an enough run, among those decided (neither
    verdict open)."""
    right = decided = 0
    for key, verdicts in alone.items():
        each = runs[key]["causes"]
        for cause, v in verdicts.items():
            x = "right" if v == "real" or each.get(cause) == "needed" else v
            if x == "open" and each.get(cause, "open") == "open":
                continue
            decided += 1
            right += x == "right"
    share = round(right / decided, 3) if decided else None
    return {"right": right, "decided": decided, "share": share}


if __name__ == "__main__":
    sys.exit(main())
