"""One request of the service in its own process: `python -m va2pddl.service.worker`.

The process imports va2pddl's planning modules first (so that a spare worker is warm when
its request comes), then reads one JSON request from stdin, writes the domain and problem
into a temporary folder (as `domain.pddl`/`problem.pddl`, or `.va` for the DSL, so that an
error names `domain.pddl:3:7` and no path of the server), explains, and prints one JSON
answer. SIGTERM ends it through the normal exception path, so that the planner call under
way is killed with its process group (engines/solve.py).
"""

from __future__ import annotations

import json
import os
import signal
import sys
import tempfile
from pathlib import Path


def _stop(signum, _frame):
    raise KeyboardInterrupt(f"signal {signum}")


def answer(request: dict) -> dict:
    """Explain the request's task: `{"ok": true, "explain": <the explain JSON>, "text": ...}`
    or `{"ok": false, "error": "domain.pddl:3:7: ..."}` for a bad file or option."""
    from rich.text import Text

    from .. import api, report
    from ..defaults import MAX_REPAIR_CALLS
    from ..errors import Source, Va2pddlError
    from ..pddl.files import broken_pddl, is_pddl
    from ..repair import Bounds

    options = request.get("options", {})
    with tempfile.TemporaryDirectory(prefix="va2pddl-serve-") as tmp:
        os.chdir(tmp)
        try:
            names = []
            for which in ("domain", "problem"):
                text = request[which]
                src = Source(which, text)
                suffix = ".pddl" if is_pddl(src) or broken_pddl(src) else ".va"
                Path(which + suffix).write_text(text, encoding="utf-8")
                names.append(which + suffix)
            task = api.load(*names)
            e = api.explain(
                task,
                options.get("planner", "auto"),
                timeout=options.get("timeout"),
                call_timeout=options.get("call_timeout"),
                mode=options.get("mode", "fast"),
                # one worker a slot, one planner process a core: the checks one at a time
                # /explain searches repairs as `va2pddl explain` does; /solve only if asked
                repair=Bounds(options.get("repairs", MAX_REPAIR_CALLS), jobs=1),
            )
        except Va2pddlError as err:
            return {"ok": False, "error": str(err)}
        except Exception as err:  # a bug of va2pddl's: said as one, never a traceback
            return {"ok": False, "internal": True, "error": f"internal error: {err!r}"}
        finally:
            os.chdir("/")
    text = Text.from_markup(report.as_text(e)).plain
    return {"ok": True, "explain": e.to_dict(), "text": text}


def main() -> None:
    signal.signal(signal.SIGTERM, _stop)
    from ..engines.deferred import defer

    defer()  # as the CLI does: ConfigSpace only where used
    from .. import api  # noqa: F401  warm: UP's engines load before the request comes

    request = json.loads(sys.stdin.read() or "{}")
    try:
        out = answer(request)
    except KeyboardInterrupt:
        sys.exit(130)
    sys.stdout.write(json.dumps(out))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
