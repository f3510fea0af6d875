"""Generated tasks of the rooms world (templates/rooms/domain.va), written as DSL text."""

from __future__ import annotations

_VALUES = (
    "doorStatusValue(opened). doorStatusValue(closed). "
    "handStatusValue(empty). handStatusValue(full)."
)


def corridor(rooms: int, solvable: bool = False) -> str:
    """N rooms in a row; each door closed, its key on a table in the room before it.

    Unsolvable (solvable=False): the last key lies behind its own door, in the last room.
    """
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
    return (
        f"% corridor of {rooms} rooms ({kind})\n"
        f"init {{\n  {body}\n}}\ngoal {{ robAt(room{rooms - 1}). }}\n"
    )
