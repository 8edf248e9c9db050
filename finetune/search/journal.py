"""The JSON history of a search, which is also what ``--resume`` replays.

The history holds the run's settings (``header``) and every evaluation in the order the
optimiser asked for it: the unit point, the parameter values and the fitness figures. It is
rewritten atomically after every batch, so a killed run leaves a complete history of the batches
it finished. A resumed run starts the same seeded optimiser from the beginning; its first
evaluations are answered from the history (the optimiser must ask for exactly the recorded
points, else the history belongs to another run) and the rest are computed, so the resumed run
ends where an uninterrupted one would.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from k2p.motion.errors import ConfigError, FormatError
from k2p.motion.fileio import write_atomic

SCHEMA_VERSION = 1


class Journal:
    def __init__(self, path: Path, header: Mapping, entries: list[dict] | None = None, wall_s: float = 0.0) -> None:
        self.path = Path(path)
        self.header = dict(header)
        self.entries: list[dict] = list(entries or [])
        self.wall_s = wall_s
        """Wall time of the evaluations so far, summed over the sessions of the run [s]."""

    @classmethod
    def resume(cls, path: Path, header: Mapping) -> Journal:
        """The history at ``path`` if it belongs to a run with this ``header``; else an error
        naming the first setting that differs."""
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except FileNotFoundError:
            return cls(path, header)
        except (OSError, ValueError) as exc:
            raise FormatError(path, None, f"not a k2p tune history ({exc})", "the JSON history of k2p tune") from None
        if not isinstance(data, dict) or data.get("schema_version") != SCHEMA_VERSION:
            raise FormatError(path, None, "not a k2p tune history of this version", f"schema_version {SCHEMA_VERSION}")
        old = data.get("header", {})
        for key in sorted(set(old) | set(header)):
            if key in ("command",):
                continue
            if _plain(old.get(key)) != _plain(header.get(key)):
                raise ConfigError(
                    f"--resume: {path} is from a run with other settings ({key}: "
                    f"{old.get(key)!r} there, {header.get(key)!r} now); use another -o or drop --resume"
                )
        return cls(path, header, data.get("evaluations", []), float(data.get("wall_s", 0.0)))

    def replayed(self, index: int, unit: np.ndarray) -> dict | None:
        """The recorded evaluation ``index`` if there is one; it must be at ``unit``."""
        if index >= len(self.entries):
            return None
        entry = self.entries[index]
        if not np.allclose(entry["unit"], unit, rtol=0.0, atol=1e-12):
            raise ConfigError(
                f"--resume: evaluation {index} of {self.path} is at another point than this run "
                "asks for; the history is not from this run (same settings, other code?)"
            )
        return entry

    def add(self, entry: dict) -> None:
        self.entries.append(entry)

    def best(self) -> dict | None:
        return max(self.entries, key=lambda e: e["fitness"]["value"], default=None)

    def save(self, **extra) -> None:
        data = {
            "schema_version": SCHEMA_VERSION,
            "header": self.header,
            "wall_s": round(self.wall_s, 3),
            **extra,
            "best": self.best(),
            "evaluations": self.entries,
        }
        write_atomic(self.path, json.dumps(data, indent=1) + "\n")


def _plain(value):
    return json.loads(json.dumps(value))
