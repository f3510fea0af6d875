"""scripts/planutils/va2pddl/manifest.json has the keys planutils documents (name,
description, install-size, dependencies; each service's args, call and return), returns
JSON, and each service's call, run as planutils would run it, writes the JSON it names."""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys

import pytest

from .conftest import ROOT, TEMPLATES

PACKAGE = ROOT / "scripts" / "planutils" / "va2pddl"
MANIFEST = json.loads((PACKAGE / "manifest.json").read_text())


def test_the_manifest_has_the_documented_keys():
    assert {"name", "description", "install-size", "dependencies"} <= set(MANIFEST)
    assert isinstance(MANIFEST["dependencies"], list)
    services = MANIFEST["endpoint"]["services"]
    assert set(services) == {"solve", "explain"}
    for service in services.values():
        assert set(service) == {"args", "call", "return"}
        names = [a["name"] for a in service["args"]]
        assert names[:2] == ["domain", "problem"]
        assert all({"name", "type", "description"} <= set(a) for a in service["args"])
        assert set(re.findall(r"\{(\w+)\}", service["call"])) == {"package_name", *names}
        assert service["return"]["type"] == "json" and service["return"]["files"]
    for script in ("install", "run", "uninstall"):
        assert (PACKAGE / script).stat().st_mode & 0o111


@pytest.mark.parametrize(
    ("service", "problem", "status"),
    [("solve", "solvable.va", "solved"), ("explain", "case2.va", "layout")],
)
def test_each_service_call_writes_its_json(service, problem, status, tmp_path):
    spec = MANIFEST["endpoint"]["services"][service]
    values = {a["name"]: str(a.get("default", "")) for a in spec["args"]}
    values["domain"] = str(TEMPLATES / "rooms" / "domain.va")
    values["problem"] = str(TEMPLATES / "rooms" / problem)
    words = []
    for word in shlex.split(spec["call"]):
        if word == "{package_name}":
            words += [sys.executable, "-m", "va2pddl.cli"]
        else:
            words.append(word.format(**values))
    r = subprocess.run(words, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    (returned,) = tmp_path.glob(spec["return"]["files"])
    assert json.loads(returned.read_text())["status"] == status
