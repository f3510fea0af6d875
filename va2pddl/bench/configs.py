"""The planner configurations a benchmark compares: a planner of the registry and a mode."""

from __future__ import annotations

from dataclasses import dataclass

from ..defaults import SWITCH_SECONDS


@dataclass(frozen=True)
class Config:
    name: str
    planner: str  # a name of `va2pddl engines`, or auto
    mode: str  # api.MODES: naive (the paper's stages as they are) or fast
    note: str
    prune: bool | None = None  # None: the mode's default (on in the fast mode)
    repairs: int | None = None  # the repair search's calls; None: explain's default
    prover: bool = True  # SymK beside fd-greedy in the fast mode (api.explain)
    blocked_last: bool = False  # statically blocked atoms last (api.explain)
    missing_fact: bool | None = None  # None: the mode's default (on in the fast mode)


CONFIGS: dict[str, Config] = {
    c.name: c
    for c in (
        Config(
            "naive",
            "fast-downward-opt",
            "naive",
            "the paper's costs with a cost-optimal planner (FD A* LM-cut) at every stage",
        ),
        Config("enhsp-opt", "enhsp-opt", "naive", "ENHSP A* h^rmax at every stage"),
        Config("symk", "symk-opt", "naive", "SymK symbolic search (cost-optimal) at every stage"),
        Config(
            "greedy",
            "fd-greedy",
            "naive",
            f"FD greedy h^FF on the real costs at every stage (fd-greedy-2q after "
            f"{SWITCH_SECONDS:g} s), every virtual action",
        ),
        Config(
            "default",
            "auto",
            "fast",
            "va2pddl's default: lama-first at stage 0, then fd-greedy (beside SymK's prover "
            "where up-symk is installed) with the semi virtual actions of relaxed-reachable "
            "atoms pruned",
        ),
        Config(
            "no-prover",
            "auto",
            "fast",
            "the default with fd-greedy alone at the stages with virtual actions",
            prover=False,
        ),
        Config(
            "blocked-last",
            "auto",
            "fast",
            "the default with the goal-list calls first tried without the semi virtual "
            "actions of statically blocked atoms (--blocked-last)",
            blocked_last=True,
        ),
        Config(
            "no-missing-fact",
            "auto",
            "fast",
            "the default without the search for a missing static fact (--no-missing-fact)",
            missing_fact=False,
        ),
        Config(
            "fast-unpruned",
            "auto",
            "fast",
            "the default without the pruning",
            prune=False,
        ),
        Config(
            "no-repairs",
            "auto",
            "fast",
            "the default without the repair search (--repairs 0)",
            repairs=0,
        ),
        Config(
            "naive-pruned",
            "fast-downward-opt",
            "naive",
            "naive, with the pruning",
            prune=True,
        ),
    )
}


def get(name: str) -> Config:
    """A configuration by name; a planner of the registry is a naive configuration."""
    from ..engines import PLANNERS
    from ..errors import Va2pddlError

    if name in CONFIGS:
        return CONFIGS[name]
    if name in PLANNERS:
        return Config(name, name, "naive", f"{name} at every stage")
    known = ", ".join([*CONFIGS, *PLANNERS])
    raise Va2pddlError(f"unknown configuration {name!r}; expected one of: {known}")


def resolve(names: list[str]) -> list[str]:
    """Check configuration names (each `get` knows); duplicates dropped."""
    from ..errors import Va2pddlError

    if not names:
        raise Va2pddlError("--planners: give at least one configuration")
    for name in names:
        get(name)
    return list(dict.fromkeys(names))
