"""Generated tasks of the rooms world (templates/rooms/), written as DSL text, each with the
ground truth an explanation must meet.

Every generator is deterministic: the same arguments (and seed) give the same text.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

_VALUES = (
    "doorStatusValue(opened). doorStatusValue(closed). "
    "handStatusValue(empty). handStatusValue(full)."
)

#: the domain files of templates/rooms/ that the generated problems use
ROOMS, NO_OPEN, CARD = "rooms/domain.va", "rooms/domain_no_open.va", "rooms/domain_card.va"


@dataclass(frozen=True)
class World:
    """A generated problem: its DSL text, the domain it needs, and what must be explained.

    `names` are the objects the explanation must name: in the ring for a layout problem, in
    the virtual steps for a lack of action, in the unmet atoms for a static one.
    """

    problem: str
    domain: str  # a file of templates/, e.g. rooms/domain.va
    status: str  # the expected explanation status
    names: tuple[str, ...] = ()


def corridor(rooms: int, solvable: bool = False) -> str:
    """N rooms in a row; each door closed, its key on a table in the room before it.

    Unsolvable (solvable=False): the last key lies behind its own door, in the last room.
    """
    return corridor_world(rooms, solvable).problem


def corridor_world(rooms: int, solvable: bool = False) -> World:
    if rooms < 2:
        raise ValueError("a corridor needs at least 2 rooms")
    facts = [_VALUES, "hand(hand1). handStatus(hand1, empty). robAt(room0)."]
    for i in range(rooms):
        facts.append(f"room(room{i}). table(table{i}). inRoom(table{i}, room{i}).")
    for i in range(1, rooms):
        d, k, a, b = f"door{i}", f"key{i}", f"room{i - 1}", f"room{i}"
        facts.append(
            f"door({d}). connected({d}, {a}, {b}). connected({d}, {b}, {a}). "
            f"doorStatus({d}, closed). key({k}). keyDoor({k}, {d})."
        )
        behind = i == rooms - 1 and not solvable
        facts.append(f"isPlaced({k}, table{i if behind else i - 1}).")
    kind = "solvable" if solvable else "layout failure: the last key is behind its own door"
    body = "\n  ".join(facts)
    text = (
        f"% corridor of {rooms} rooms ({kind})\n"
        f"init {{\n  {body}\n}}\ngoal {{ robAt(room{rooms - 1}). }}\n"
    )
    last = rooms - 1
    if solvable:
        return World(text, ROOMS, "solved")
    return World(text, ROOMS, "layout", (f"door{last}", f"key{last}"))


#: the flaws a grid task can have, and the explanation status each must give
GRID_FLAWS = {
    "none": "solved",
    "lack": "lack_of_action",  # no openDoor action
    "layout": "layout",  # the goal door's key lies behind that door
    "static": "static_unmet",  # only cards can be picked up; the goal door's key is none
    "lack_layout": "lack_of_action_and_layout",  # no openDoor, and a goal key is nowhere
}


def grid(size: int, flaw: str = "none", seed: int = 0) -> World:
    """A size x size grid of rooms, a closed door between neighbours, the robot in a corner
    and the goal in the opposite one, which has a single door (the goal door).

    Keys are placed by a seeded walk: each door's key lies in a room that is reached before
    that door is needed, so the flawless task is solvable; the flaw changes one thing.
    """
    if flaw not in GRID_FLAWS:
        raise ValueError(f"unknown flaw {flaw!r}; expected one of {', '.join(GRID_FLAWS)}")
    if size < 2:
        raise ValueError("a grid needs at least 2 x 2 rooms")
    rng = random.Random(f"grid-{size}-{seed}")
    rooms = [(r, c) for r in range(size) for c in range(size)]
    name = {rc: f"r{rc[0]}_{rc[1]}" for rc in rooms}
    goal = (size - 1, size - 1)
    doors = []
    for r, c in rooms:
        for nb in ((r + 1, c), (r, c + 1)):
            if nb in name:
                doors.append(((r, c), nb))
    # The goal room keeps one door, from the room above it.
    goal_door = ((size - 2, size - 1), goal)
    doors = [d for d in doors if goal not in d or d == goal_door]
    # A seeded search from the start decides which room each door's key lies in.
    reached = [(0, 0)]
    frontier = [d for d in doors if (0, 0) in d]
    place: dict[tuple, tuple] = {}
    while frontier:
        d = frontier.pop(rng.randrange(len(frontier)))
        if d in place:
            continue
        place[d] = rng.choice(reached)
        new = d[1] if d[0] in reached else d[0]
        if new not in reached:
            reached.append(new)
            frontier += [e for e in doors if new in e and e not in place]
    dn = {d: f"door_{name[d[0]]}_{name[d[1]]}" for d in doors}
    kn = {d: f"key_{name[d[0]]}_{name[d[1]]}" for d in doors}
    facts = [_VALUES, f"hand(hand1). handStatus(hand1, empty). robAt({name[(0, 0)]})."]
    for rc in rooms:
        facts.append(f"room({name[rc]}). table(t_{name[rc]}). inRoom(t_{name[rc]}, {name[rc]}).")
    gk = kn[goal_door]
    for d in doors:
        a, b = name[d[0]], name[d[1]]
        facts.append(
            f"door({dn[d]}). connected({dn[d]}, {a}, {b}). connected({dn[d]}, {b}, {a}). "
            f"doorStatus({dn[d]}, closed). key({kn[d]}). keyDoor({kn[d]}, {dn[d]})."
        )
        room = goal if (flaw == "layout" and d == goal_door) else place[d]
        if flaw == "lack_layout" and d == goal_door:
            continue  # the goal door's key is nowhere: on no table and in no hand
        facts.append(f"isPlaced({kn[d]}, t_{name[room]}).")
        if flaw == "static" and d != goal_door:
            facts.append(f"isCard({kn[d]}).")
    goals = [f"robAt({name[goal]})"]
    if flaw == "lack_layout":
        goals.append(f"isPlaced({gk}, t_{name[goal]})")
    body = "\n  ".join(facts)
    text = (
        f"% grid of {size} x {size} rooms, seed {seed}, flaw: {flaw}\n"
        f"init {{\n  {body}\n}}\ngoal {{ {' & '.join(goals)}. }}\n"
    )
    domain = {"lack": NO_OPEN, "lack_layout": NO_OPEN, "static": CARD}.get(flaw, ROOMS)
    names = {
        "none": (),
        "lack": (dn[goal_door],),
        "layout": (dn[goal_door], gk),
        "static": (gk,),
        "lack_layout": (dn[goal_door], gk),
    }[flaw]
    return World(text, domain, GRID_FLAWS[flaw], names)
