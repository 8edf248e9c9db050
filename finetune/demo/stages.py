"""Stage stamps: a demo stage is reused only when what went in and what came out are unchanged.

A stage's *key* is the sha256 of a JSON description of its inputs: its settings and the sha256
of every input file (so a changed kick file changes the dataset's key, the new dataset the
clone's, and so on down the chain). When a stage finishes, ``DIR/.stages/<name>.json`` records
the key and the sha256 of each output file, written atomically after the outputs. A later run
reuses the stage only if the stamp's key equals the new key and every output file still has the
recorded sha256; anything else (no stamp, other settings, an edited or missing output, a run
killed before the stamp) runs the stage again.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from k2p.motion.dataset import file_sha256
from k2p.motion.fileio import write_atomic

STAMPS = ".stages"


def stage_key(inputs: dict) -> str:
    """The key of a stage from a JSON-able description of its inputs (order of keys ignored)."""
    return hashlib.sha256(json.dumps(inputs, sort_keys=True, default=str).encode()).hexdigest()


@dataclass(frozen=True)
class Stages:
    """The stamps of one demo folder."""

    folder: Path

    def _stamp(self, name: str) -> Path:
        return self.folder / STAMPS / f"{name}.json"

    def reusable(self, name: str, key: str) -> bool:
        """Did stage ``name`` finish with this key, and are its outputs still what it wrote?"""
        try:
            stamp = json.loads(self._stamp(name).read_text(encoding="utf-8"))
            if stamp["key"] != key:
                return False
            return all(file_sha256(self.folder / rel) == sha for rel, sha in stamp["outputs"].items())
        except (OSError, ValueError, KeyError, TypeError):
            return False

    def finish(self, name: str, key: str, outputs: list[Path], wall_s: float) -> None:
        """Record that stage ``name`` wrote ``outputs`` (inside the folder) under ``key`` in ``wall_s``."""
        recorded = {str(p.relative_to(self.folder)): file_sha256(p) for p in outputs}
        stamp = {"key": key, "outputs": recorded, "wall_s": wall_s}
        write_atomic(self._stamp(name), json.dumps(stamp, indent=2) + "\n")

    def wall_s(self, name: str) -> float | None:
        """The wall time of the run that made a finished stage's outputs."""
        try:
            return float(json.loads(self._stamp(name).read_text(encoding="utf-8"))["wall_s"])
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def forget(self, name: str) -> None:
        self._stamp(name).unlink(missing_ok=True)

    def started_with(self, name: str) -> str | None:
        """The key a stage that resumes partial work (fine-tuning) was started with, if any."""
        try:
            return json.loads(self._stamp(f"{name}.started").read_text(encoding="utf-8"))["key"]
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def start(self, name: str, key: str) -> None:
        write_atomic(self._stamp(f"{name}.started"), json.dumps({"key": key}) + "\n")
