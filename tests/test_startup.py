"""The commands that do not plan import neither UP's engines nor, on a DSL task, UP at all
(their start-up is measured by benchmarks/startup.py, not here)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ROOMS = ROOT / "templates" / "rooms"

PROBE = """
import sys
from va2pddl.cli import run
sys.argv = ["va2pddl", *sys.argv[1:]]
try:
    run()
except SystemExit as e:
    code = e.code
from va2pddl.engines import deferred  # its stand-in for ConfigSpace is no import of it
heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("unified_planning", "networkx",
    "ConfigSpace", "scipy", "pydantic") and (m not in deferred.DEFERRED or deferred.loaded(m)))
print("HEAVY:" + ",".join(heavy), file=sys.stderr)
"""


@pytest.mark.parametrize(
    "args",
    [
        ["--help"],
        ["compile", str(ROOMS / "domain.va"), str(ROOMS / "case2.va"), "-o", "{out}"],
        [
            "compile",
            str(ROOMS / "domain.va"),
            str(ROOMS / "case2.va"),
            "--virtual",
            "all",
            "-o",
            "{out}",
        ],
        ["virtual", str(ROOMS / "domain.va"), str(ROOMS / "case1.va")],
        ["engines"],
    ],
    ids=["help", "compile", "compile-virtual", "virtual", "engines"],
)
def test_a_command_that_does_not_plan_imports_no_up(args, tmp_path):
    args = [a.replace("{out}", str(tmp_path / "out")) for a in args]
    r = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0, r.stderr
    heavy = r.stderr.rsplit("HEAVY:", 1)[1].strip()
    assert heavy == "", f"imported: {heavy}"
    if args[0] == "compile":
        assert (tmp_path / "out" / "domain.pddl").read_text().startswith("(define (domain")


def test_explain_still_imports_up_and_plans(tmp_path):
    """The probe can fail: a command that plans does import UP."""
    r = subprocess.run(
        [sys.executable, "-c", PROBE, "plan", str(ROOMS / "domain.va"), str(ROOMS / "solvable.va")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert "unified_planning" in r.stderr.rsplit("HEAVY:", 1)[1]


def _explain_case1(probe: str) -> subprocess.CompletedProcess[str]:
    """The probe on `explain` of Case 1 in a fresh interpreter: it ends well, with the
    explanation as ever."""
    args = ["explain", str(ROOMS / "domain_no_open.va"), str(ROOMS / "case1.va")]
    r = subprocess.run(
        [sys.executable, "-c", probe, *args], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    assert "doorStatus(door12, opened)" in r.stdout, r.stdout
    return r


def test_a_command_that_plans_loads_no_configspace_yet_ups_use_of_it_works(tmp_path):
    """UP's engines import ConfigSpace (and it scipy.stats) for one method that no command
    calls: the CLI defers it (engines/deferred.py), the explanation is the same, and the
    method still gets a real ConfigurationSpace, which loads it."""
    probe = PROBE + (
        "from va2pddl.engines import deferred\n"
        "print('LOADED:' + str(deferred.loaded()), file=sys.stderr)\n"
        "from unified_planning.engines.engine import Engine\n"
        "import ConfigSpace\n"
        "space = Engine.get_configuration_space()\n"
        "print('USED:' + type(space).__module__ + ' '\n"
        "    + str(isinstance(space, ConfigSpace.ConfigurationSpace))\n"
        "    + ' ' + str(deferred.loaded()), file=sys.stderr)\n"
    )
    r = _explain_case1(probe)
    heavy = r.stderr.rsplit("HEAVY:", 1)[1].split("\n", 1)[0].split(",")
    assert "unified_planning.engines.engine" in heavy and "scipy" not in heavy, heavy
    assert "LOADED:False" in r.stderr
    assert "USED:ConfigSpace.configuration_space True True" in r.stderr, r.stderr


def test_a_command_that_plans_loads_no_networkx_yet_ups_use_of_it_works(tmp_path):
    """UP's model and plans import networkx for the causal graph and partial-order plans,
    which no command asks for: the CLI defers it too (engines/deferred.py), and UP's uses
    of it still get real graphs, which load it."""
    probe = PROBE + (
        "print('NX:' + str(deferred.loaded('networkx')), file=sys.stderr)\n"
        "import networkx\n"
        "from unified_planning.shortcuts import Problem, InstantaneousAction, Fluent, BoolType\n"
        "from unified_planning.plans import SequentialPlan, PlanKind\n"
        "from unified_planning.model import generate_causal_graph\n"
        "from unified_planning.plans.plan import ActionInstance\n"
        "p = Problem('p'); f = Fluent('f', BoolType())\n"
        "p.add_fluent(f, default_initial_value=False)\n"
        "a = InstantaneousAction('a'); a.add_effect(f, True); p.add_action(a); p.add_goal(f)\n"
        "graph, _ = generate_causal_graph(p)\n"
        "order = SequentialPlan([ActionInstance(a)]).convert_to(PlanKind.PARTIAL_ORDER_PLAN, p)\n"
        "print('GRAPH:' + str(isinstance(graph, networkx.DiGraph)) + ' '\n"
        "    + str(type(graph) is networkx.DiGraph) + ' ' + str(len(order.get_adjacency_list))\n"
        "    + ' ' + str(deferred.loaded('networkx')), file=sys.stderr)\n"
    )
    r = _explain_case1(probe)
    assert "NX:False" in r.stderr, r.stderr
    assert "GRAPH:True True 1 True" in r.stderr, r.stderr


def test_the_bench_worker_loads_no_configspace_either():
    """`va2pddl bench` runs each task in a worker process; it defers ConfigSpace as the CLI
    does (`-X importtime` lists every module a process imports)."""
    r = subprocess.run(
        [
            sys.executable,
            "-X",
            "importtime",
            "-m",
            "va2pddl.bench.worker",
            "--domain",
            str(ROOMS / "domain_no_open.va"),
            "--problem",
            str(ROOMS / "case1.va"),
            "--config",
            "default",
            "--timeout",
            "60",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    imported = [line.rsplit("|", 1)[-1].strip() for line in r.stderr.splitlines()]
    assert "unified_planning.engines.engine" in imported
    assert not [m for m in imported if m.split(".")[0] in ("ConfigSpace", "scipy")]
    assert '"status": "lack_of_action"' in r.stdout, r.stdout


def test_the_deferred_configspace_answers_as_the_real_one():
    """Before its first use the stand-in is not loaded; a name of the package (its
    version) loads it and gives the real package's answer, and `import ConfigSpace` is
    then the real package."""
    probe = (
        "import sys\n"
        "from va2pddl.engines import deferred\n"
        "assert deferred.defer() and not deferred.loaded()\n"
        "import ConfigSpace\n"
        "told = ConfigSpace.__version__\n"
        "assert deferred.loaded() and not deferred.defer()\n"
        "import ConfigSpace as again\n"
        "assert again is sys.modules['ConfigSpace'] and again is not ConfigSpace\n"
        "assert told == again.__version__ and told[0].isdigit(), told\n"
        "print('OK')\n"
    )
    _prints_ok(probe)


def test_once_ups_engines_are_in_configspace_is_imported_as_ever():
    """After UP's engines bound the stand-in, it leaves sys.modules (deferred.settle): a
    submodule imported first, a pickled space and threads that make spaces at once all
    get the real package, one copy of it."""
    probe = (
        "import pickle, sys, threading\n"
        "from va2pddl.engines import deferred\n"
        "assert deferred.defer()\n"
        "import va2pddl.engines.solve\n"
        "assert 'ConfigSpace' not in sys.modules and not deferred.loaded()\n"
        "from ConfigSpace.configuration_space import ConfigurationSpace as C\n"
        "import ConfigSpace\n"
        "assert C is ConfigSpace.ConfigurationSpace and deferred.loaded()\n"
        "space = pickle.loads(pickle.dumps(C({'a': [1, 2]})))\n"
        "assert isinstance(space, C) and list(space) == ['a'], space\n"
        "from unified_planning.engines.engine import Engine\n"
        "made = []\n"
        "ts = [threading.Thread(target=lambda: made.append(Engine.get_configuration_space()))\n"
        "      for _ in range(4)]\n"
        "[t.start() for t in ts]; [t.join() for t in ts]\n"
        "assert len(made) == 4 and all(type(m) is C for m in made), made\n"
        "print('OK')\n"
    )
    _prints_ok(probe)


def _prints_ok(probe: str) -> None:
    """The probe, run in a fresh interpreter, passes its asserts and prints OK."""
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "OK", r.stderr
