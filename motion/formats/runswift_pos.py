"""rUNSWift poses (``.pos``, keyframe-formats.md §8), real Nao.

``!`` lines: 25 angles in degrees (HY HP LSP LSR LEY LER LWY LHYP LHR LHP LKP LAP LAR RHR RHP
RKP RAP RAR RSP RSR REY RER RWY LH RH) and DUR in ms; ``$`` lines are stiffnesses (skipped);
every other line is a comment. Angles map to the sim by ``spl.real_row_to_targets`` (LHYP
drives both sim hip yaw-pitch joints); execution ``linear`` (rUNSWift interpolates, inferred).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import FormatError
from ..keyframe import Execution, Keyframe, KeyframeMotion
from .common import FormatSpec, ReadOptions, decode_text, drop_warning, parse_number, pick_robot_type
from .spl import real_row_to_targets

COLUMNS = ("HY HP LSP LSR LEY LER LWY LHYP LHR LHP LKP LAP LAR RHR RHP RKP RAP RAR "
           "RSP RSR REY RER RWY LH RH").split()  # fmt: skip


def read(data: bytes, path: Path, opts: ReadOptions) -> KeyframeMotion:
    text = decode_text(data, path)
    robot_type = pick_robot_type(opts)
    frames = []
    dropped: dict[str, list[int]] = {}
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line.startswith("!"):
            continue
        tokens = line[1:].split()
        if len(tokens) != len(COLUMNS) + 1:
            raise FormatError(path, n, f"{len(tokens)} numbers after '!'", f"{len(COLUMNS)} angles and DUR (ms)")
        values = {s: parse_number(t, path, n, f"angle of {s}") for s, t in zip(COLUMNS, tokens, strict=False)}
        duration = parse_number(tokens[-1], path, n, "DUR") / 1000.0
        if duration <= 0:
            raise FormatError(path, n, f"DUR {tokens[-1]} is not positive", "a duration > 0 ms")
        targets = real_row_to_targets(values, robot_type, path, n, opts.strict, dropped)
        frames.append(Keyframe(duration, targets, source_line=n))
    if not frames:
        raise FormatError(path, None, "no '!' pose lines", "lines '! <25 angles> <DUR ms>'")
    drop_warning(path, dropped, "the simulated Nao has no wrists or hands")
    return KeyframeMotion(
        tuple(frames), robot_type, Execution.LINEAR, path.name.split(".")[0], source=f"{path} (runswift-pos)"
    )


def sniff(data: bytes) -> bool:
    text = data[:8192].decode("utf-8", "replace")
    return any(line.lstrip().startswith("!") for line in text.splitlines()) and "DUR" in text


SPEC = FormatSpec("runswift-pos", "rUNSWift pose file (.pos), real Nao", (".pos",), read, sniff=sniff)
