"""The before/after table of docs/fidelity.md from two ``k2p fidelity --json`` files: BEFORE (the
MuJoCo world before calibration; optional joint traces in a JSON of label -> trace) and AFTER
(a paired run: the calibrated MuJoCo world and SimSpark). SimSpark's values are AFTER's.

    python scripts/fidelity_before_after.py BEFORE.json AFTER.json [BEFORE_TRACES.json]
"""

from __future__ import annotations

import json
import sys

import numpy as np

from k2p.motion.fidelity import Figure
from k2p.motion.fidelity import table as T


def _figure(d: dict, mujoco: dict, simspark: dict, traces: dict | None) -> Figure:
    values = {"mujoco": mujoco["values"].get("mujoco"), "simspark": simspark["values"].get("simspark")}
    values = {k: (np.nan if v is None else v) for k, v in values.items()}
    tr = {}
    if d["rule"] == "rms" and traces is not None:
        tr = {"mujoco": np.array(traces), "simspark": np.array(simspark["traces"]["simspark"])}
    return Figure(d["experiment"], d["figure"], d["unit"], d["rule"], d["bound"], values, tr)


def main(argv: list[str]) -> int:
    before = json.load(open(argv[0]))
    after = json.load(open(argv[1]))
    before_traces = json.load(open(argv[2])) if len(argv) > 2 else {}
    by_before = {(f["experiment"], f["figure"]): f for f in before["figures"]}
    rows = [
        "| experiment | figure | unit | SimSpark | before | difference | after | difference | bound |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    counts = {"before": 0, "after": 0, "compared": 0}
    for f in after["figures"]:
        key = (f["experiment"], f["figure"])
        new = _figure(f, f, f, f.get("traces", {}).get("mujoco"))
        old = _figure(f, by_before[key], f, before_traces.get(f["figure"])) if key in by_before else None
        if new.agrees() is not None:
            counts["compared"] += 1
            counts["after"] += bool(new.agrees())
            counts["before"] += bool(old is not None and old.agrees())
        mark = lambda fig: "" if fig is None or fig.agrees() is None else (" ✓" if fig.agrees() else " ✗")
        rows.append(
            "| "
            + " | ".join(
                [
                    f["experiment"],
                    f["figure"],
                    f["unit"],
                    T._fmt(new.values["simspark"], f["unit"]),
                    T._fmt(old.values["mujoco"], f["unit"]) if old else "—",
                    (T._difference(old) + mark(old)) if old else "—",
                    T._fmt(new.values["mujoco"], f["unit"]),
                    T._difference(new) + mark(new),
                    T._bound(new),
                ]
            )
            + " |"
        )
    print("\n".join(rows))
    print(
        f"\nagree: before {counts['before']} of {counts['compared']}, after {counts['after']} of {counts['compared']}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
