"""Names that tell sources apart: a kick's own name, or, when two sources share it, the shortest
path suffix that no other of them ends with (``fcportugal/slot/r0/Kick_Motion.xml`` and
``.../r4/Kick_Motion.xml`` show as ``r0/Kick_Motion`` and ``r4/Kick_Motion``)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import PurePath


def distinct_names(names: Sequence[str], paths: Sequence[str | PurePath]) -> list[str]:
    """``names`` with every name shared by several sources replaced by its source's shortest
    distinguishing path suffix (the file's extension dropped); the same file given twice is
    numbered (``x #1``, ``x #2``)."""
    if len(names) != len(paths):
        raise ValueError(f"{len(names)} names for {len(paths)} paths")
    out = list(names)
    for name in set(names):
        group = [i for i, n in enumerate(names) if n == name]
        if len(group) < 2:
            continue
        parts = {i: _parts(paths[i]) for i in group}
        for i in group:
            others = [parts[j] for j in group if parts[j] != parts[i]]
            out[i] = _shortest_suffix(parts[i], others)
        for i in group:  # the same file twice: number the copies
            same = [j for j in group if parts[j] == parts[i]]
            if len(same) > 1:
                out[i] = f"{out[i]} #{same.index(i) + 1}"
    return out


def _parts(path: str | PurePath) -> tuple[str, ...]:
    p = PurePath(path)
    stem = p.name.split(".")[0] or p.name
    return (*(part for part in p.parent.parts if part != p.anchor), stem)


def _shortest_suffix(parts: tuple[str, ...], others: list[tuple[str, ...]]) -> str:
    for k in range(1, len(parts) + 1):
        suffix = parts[-k:]
        if all(other[-k:] != suffix for other in others):
            return "/".join(suffix)
    return "/".join(parts)
