"""UT Austin Villa skill files (``.skl``) with parameter files (keyframe-formats.md §1).

Each state becomes one frame: the targets its ``settar``/``inctar``/``reset`` macros leave
(in degrees in the file, clamped to the joint range as UT does), the gain scales its
``setscale`` sets (they persist, as in UT), and the duration the UT runtime spends in it
(``wait t`` -> max(1, ceil((t - 1e-4)/0.02)) cycles; no wait -> one cycle). Execution is UT
P-control. ``inctar`` resolves at parse time: it adds to the current target, which for a joint
the skill has not set yet is the kick world's standing start (``inctar_base_deg``).
IK macros (``setfoot``, ``STARTCURVE``/``controlpoint``, ``stabilize``) need the ball position
and the Nao's IK: a skill using them is refused with the line of the macro.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from ..errors import FormatError
from ..joints import UT_ARMS_DEG, joint_names, mirror_name
from ..keyframe import Execution, Keyframe, KeyframeMotion
from ..world.stand import standing_pose_rad
from .aliases import UT_EFFECTORS, UT_NAME_OF
from .common import (
    ChoiceNote,
    FormatSpec,
    FormatWarning,
    ReadOptions,
    WriteOptions,
    decode_text,
    degrees_text,
    drop_warning,
    finite,
    pick_robot_type,
    robot_type_from_header,
    robot_type_from_name,
    target_rad,
    ut_duration_s,
)
from .mirror import mirror_value
from .ut_expr import Scanner
from .ut_params import load_param_values, substitute_tracked

# UT's `reset` pose (bodymodel.cc), degrees, raw SimSpark convention.
UT_RESET_DEG: MappingProxyType[str, MappingProxyType[str, float]] = MappingProxyType(
    {
        "HEAD": MappingProxyType({"hj1": 0.0, "hj2": -45.0}),
        "ARM_LEFT": MappingProxyType({j: a for j, a in UT_ARMS_DEG.items() if j.startswith("l")}),
        "ARM_RIGHT": MappingProxyType({j: a for j, a in UT_ARMS_DEG.items() if j.startswith("r")}),
        "LEG_LEFT": MappingProxyType(
            {"llj1": 0.0, "llj2": 6.0, "llj3": 18.0, "llj4": -30.0, "llj5": 18.0, "llj6": -6.0, "llj7": 0.0}
        ),
        "LEG_RIGHT": MappingProxyType(
            {"rlj1": 0.0, "rlj2": -6.0, "rlj3": 18.0, "rlj4": -30.0, "rlj5": 18.0, "rlj6": 6.0, "rlj7": 0.0}
        ),
    }
)
_NOOP_PARTS = ("FOOT_LEFT", "FOOT_RIGHT", "TOE_LEFT", "TOE_RIGHT", "TORSO")
_BODY_PARTS = tuple(UT_RESET_DEG) + _NOOP_PARTS
_PART_MIRROR = {"ARM_LEFT": "ARM_RIGHT", "LEG_LEFT": "LEG_RIGHT", "FOOT_LEFT": "FOOT_RIGHT", "TOE_LEFT": "TOE_RIGHT"}
_PART_MIRROR.update({v: k for k, v in list(_PART_MIRROR.items())})


def inctar_base_deg(robot_type: int) -> dict[str, float]:
    """The targets assumed before a skill starts, for ``inctar`` on joints the skill has not set
    yet: the kick world's standing start pose (``motion.world.stand.standing_pose_rad``), the
    pose every motion starts from in our world. This is the only place that assumption lives."""
    names = joint_names(robot_type)
    return {n: round(math.degrees(q), 9) for n, q in zip(names, standing_pose_rad(robot_type), strict=True)}


_IK = ("setfoot", "STARTCURVE", "stabilize")


@dataclass(frozen=True)
class Macro:
    kind: str
    line: int
    items: tuple = ()


@dataclass
class Skill:
    name: str
    line: int
    states: list[list[Macro]] = field(default_factory=list)
    state_lines: list[int] = field(default_factory=list)


def _joint(sc: Scanner) -> str | None:
    pos = sc.mark()
    token = sc.ident("a joint id (EFF_*) or 'end'")
    if token == "end":
        return None
    if token not in UT_EFFECTORS:
        raise sc.error(f"unknown joint id {token!r}", f"one of {' '.join(UT_EFFECTORS)}", pos=pos)
    return UT_EFFECTORS[token]


def _pairs(sc: Scanner, kind: str, line: int) -> Macro:
    items: list[tuple[str, float, int]] = []
    while True:
        pos = sc.mark()
        joint = _joint(sc)
        if joint is None:
            if not items:
                raise sc.error(f"{kind} without joints", f"{kind} EFF_* VALUE ... end", pos=pos)
            return Macro(kind, line, tuple(items))
        items.append((joint, sc.value(), sc.line(pos)))


def _values(sc: Scanner, n: int) -> tuple[float, ...]:
    return tuple(sc.value() for _ in range(n))


def _end(sc: Scanner) -> None:
    pos = sc.mark()
    if sc.ident("'end'") != "end":
        raise sc.error("found a word where 'end' belongs", "'end'", pos=pos)


def _leg(sc: Scanner) -> str:
    pos = sc.mark()
    leg = sc.ident("LEG_LEFT or LEG_RIGHT")
    if leg not in ("LEG_LEFT", "LEG_RIGHT"):
        raise sc.error(f"unknown leg {leg!r}", "LEG_LEFT or LEG_RIGHT", pos=pos)
    return leg


def _state(sc: Scanner) -> list[Macro]:
    macros: list[Macro] = []
    while True:
        pos = sc.mark()
        line = sc.line()
        kw = sc.ident("a macro (settar, inctar, setscale, reset, wait, setfoot, STARTCURVE, stabilize) or ENDSTATE")
        if kw == "ENDSTATE":
            return macros
        if kw in ("settar", "inctar", "setscale"):
            macros.append(_pairs(sc, kw, line))
        elif kw == "reset":
            parts = []
            while True:
                ppos = sc.mark()
                part = sc.ident("a body part or 'end'")
                if part == "end":
                    break
                if part not in _BODY_PARTS:
                    raise sc.error(f"unknown body part {part!r}", f"one of {' '.join(_BODY_PARTS)}", pos=ppos)
                parts.append(part)
            if not parts:
                raise sc.error("reset without body parts", "reset HEAD|ARM_LEFT|... end", pos=pos)
            macros.append(Macro("reset", line, tuple(parts)))
        elif kw == "wait":
            value = sc.value()
            _end(sc)
            macros.append(Macro("wait", line, (value,)))
        elif kw == "setfoot":
            leg = _leg(sc)
            vals = _values(sc, 6)
            _end(sc)
            macros.append(Macro("setfoot", line, (leg, vals)))
        elif kw == "stabilize":
            leg = _leg(sc)
            vals = _values(sc, 2)
            _end(sc)
            macros.append(Macro("stabilize", line, (leg, vals)))
        elif kw == "STARTCURVE":
            leg = _leg(sc)
            points = []
            while True:
                ppos = sc.mark()
                word = sc.ident("controlpoint or ENDCURVE")
                if word == "ENDCURVE":
                    break
                if word != "controlpoint":
                    raise sc.error(f"found {word!r} in a curve", "controlpoint or ENDCURVE", pos=ppos)
                points.append(_values(sc, 6))
                _end(sc)
            if not points:
                raise sc.error("a curve without control points", "controlpoint x y z roll pitch yaw end", pos=pos)
            macros.append(Macro("STARTCURVE", line, (leg, tuple(points))))
        else:
            raise sc.error(
                f"unknown macro {kw!r}",
                "settar, inctar, setscale, reset, wait, setfoot, STARTCURVE, stabilize or ENDSTATE",
                pos=pos,
            )


def _reflect(states: list[list[Macro]]) -> list[list[Macro]]:
    """REFLECTSKILL: swap sides; negate settar/inctar of the mirror-negated joints, head kept."""
    out = []
    for macros in states:
        new = []
        for m in macros:
            if m.kind in ("settar", "inctar"):
                items = tuple((*mirror_value(j, v, keep_head=True), line) for j, v, line in m.items)
                new.append(Macro(m.kind, m.line, items))
            elif m.kind == "setscale":
                new.append(Macro(m.kind, m.line, tuple((mirror_name(j), v, line) for j, v, line in m.items)))
            elif m.kind == "reset":
                new.append(Macro(m.kind, m.line, tuple(_PART_MIRROR.get(p, p) for p in m.items)))
            else:
                new.append(m)  # IK macros: refused when resolved anyway
        out.append(new)
    return out


def parse_skills(text: str, path: Path, substitutions: tuple = ()) -> dict[str, Skill]:
    """Every skill in a (parameter-substituted) skill file, reflected ones included, in order
    (``substitutions``: where the parameter values went, for errors in them)."""
    sc = Scanner(text, path, substitutions)
    skills: dict[str, Skill] = {}
    while not sc.at_end():
        pos = sc.mark()
        line = sc.line()
        kw = sc.ident("STARTSKILL or REFLECTSKILL")
        if kw == "STARTSKILL":
            name = sc.ident("a skill name")
            if name in skills:
                raise sc.error(f"skill {name} is defined twice", "one definition per skill", pos=pos)
            skill = Skill(name, line)
            while True:
                spos = sc.mark()
                word = sc.ident("STARTSTATE or ENDSKILL")
                if word == "ENDSKILL":
                    break
                if word != "STARTSTATE":
                    raise sc.error(f"found {word!r} in skill {name}", "STARTSTATE or ENDSKILL", pos=spos)
                skill.state_lines.append(sc.line(spos))
                skill.states.append(_state(sc))
            if not skill.states:
                raise sc.error(f"skill {name} has no states", "at least one STARTSTATE ... ENDSTATE", pos=pos)
            skills[name] = skill
        elif kw == "REFLECTSKILL":
            src = sc.ident("the name of the skill to reflect")
            dst = sc.ident("the name of the reflected skill")
            if src not in skills:
                raise sc.error(f"REFLECTSKILL of {src}, which is not defined before", "a skill defined above", pos=pos)
            if dst in skills:
                raise sc.error(f"skill {dst} is defined twice", "one definition per skill", pos=pos)
            skills[dst] = Skill(dst, line, _reflect(skills[src].states), list(skills[src].state_lines))
        else:
            raise sc.error(f"found {kw!r}", "STARTSKILL or REFLECTSKILL", pos=pos)
    if not skills:
        raise FormatError(path, None, "no skill in the file", "STARTSKILL NAME ... ENDSKILL")
    return skills


def _clamped_deg(joint: str, value_deg: float, robot_type: int, path: Path, line: int, strict: bool) -> float:
    rad = target_rad(joint, value_deg, robot_type, path, line, strict)
    if rad == math.radians(value_deg):
        return value_deg
    return round(math.degrees(rad), 9)  # the (integer-degree) limit, as in UT's table


def resolve_skill(skill: Skill, robot_type: int, path: Path, strict: bool, name: str | None = None) -> KeyframeMotion:
    """The KeyframeMotion of one parsed skill (see the module docstring)."""
    valid = set(joint_names(robot_type))
    current = inctar_base_deg(robot_type)
    dropped: dict[str, list[int]] = {}
    frames = []
    for macros, state_line in zip(skill.states, skill.state_lines, strict=True):
        touched: dict[str, float] = {}
        scales: dict[str, float] = {}
        wait = None
        for m in macros:
            if m.kind in _IK:
                raise FormatError(
                    path,
                    m.line,
                    f"IK macro {m.kind} (skill {skill.name}) needs the ball position "
                    "and the Nao's inverse kinematics, which this converter does not solve",
                    "a skill of settar/inctar/setscale/reset/wait only",
                )
            if m.kind in ("settar", "inctar", "setscale"):
                for joint, value, line in m.items:
                    if joint not in valid:
                        dropped.setdefault(UT_NAME_OF[joint], []).append(line)
                        continue
                    if m.kind == "setscale":
                        scales[joint] = finite(value, path, line, f"scale of {UT_NAME_OF[joint]}")
                        continue
                    target = value if m.kind == "settar" else current[joint] + value
                    current[joint] = _clamped_deg(joint, target, robot_type, path, line, strict)
                    touched[joint] = current[joint]
            elif m.kind == "reset":
                for part in m.items:
                    for joint, value in UT_RESET_DEG.get(part, {}).items():
                        if joint in valid:
                            current[joint] = touched[joint] = value
            elif m.kind == "wait":
                wait = m.items[0]
                if wait < 0:
                    warnings.warn(
                        FormatWarning(
                            path,
                            m.line,
                            f"wait {wait:g} s is negative (skill {skill.name}); "
                            "the UT runtime leaves the state after one cycle, 0.02 s",
                        ),
                        stacklevel=2,
                    )
        duration = ut_duration_s(wait) if wait is not None else ut_duration_s(0.0)
        targets = {j: math.radians(v) for j, v in touched.items()}
        frames.append(Keyframe(duration, targets, scales, source_line=state_line))
    drop_warning(
        path,
        dropped,
        f"toe joints exist only on type 4 (this is type {robot_type}); UT sends them to type-4 robots only",
    )
    return KeyframeMotion(tuple(frames), robot_type, Execution.PCONTROL, name or skill.name, source=f"{path} (ut)")


def choose_skill(skills: Mapping[str, Skill], wanted: str | None, path: Path) -> Skill:
    """The skill named ``wanted`` (with or without ``SKILL_``, any case), else the first one (a
    ``ChoiceNote`` says which, when there are several)."""
    if wanted is None:
        first = next(iter(skills.values()))
        if len(skills) > 1:
            others = ", ".join(n for n in skills if n != first.name)
            warnings.warn(
                ChoiceNote(
                    path,
                    first.line,
                    f"skill {first.name}, the first of {len(skills)} in the file (--skill picks another: {others})",
                ),
                stacklevel=3,
            )
        return first
    for name in (wanted, f"SKILL_{wanted}"):
        for key, skill in skills.items():
            if key.lower() == name.lower():
                return skill
    raise FormatError(path, None, f"no skill {wanted!r} in the file", f"one of {', '.join(skills)}")


def _skills(raw: str, path: Path, params: tuple[Path, ...]) -> dict[str, Skill]:
    text, spans = substitute_tracked(raw, load_param_values(params), path, params)
    return parse_skills(text, path, tuple(spans))


def skill_names(data: bytes, path: Path, params: tuple[Path, ...] = ()) -> list[str]:
    with warnings.catch_warnings():  # the reader says it already
        warnings.simplefilter("ignore", FormatWarning)
        return list(_skills(decode_text(data, path), path, tuple(params)))


def read(data: bytes, path: Path, opts: ReadOptions) -> KeyframeMotion:
    raw = decode_text(data, path)
    skills = _skills(raw, path, opts.params)
    skill = choose_skill(skills, opts.skill, path)
    guesses = (
        [robot_type_from_header(raw)]
        + [robot_type_from_name(p) for p in reversed(opts.params)]
        + [robot_type_from_name(path)]
    )
    robot_type = pick_robot_type(opts, *guesses)
    return resolve_skill(skill, robot_type, path, opts.strict)


def skill_name_for(motion: KeyframeMotion) -> str:
    """The motion's name as a UT skill name: ``SKILL_`` and upper case, as UT's skill enum has
    them (``k2p_kick_right`` -> ``SKILL_K2P_KICK_RIGHT``)."""
    clean = re.sub(r"[^A-Za-z0-9_]+", "_", motion.name).strip("_").upper()
    clean = re.sub(r"^SKILL_", "", clean)
    return f"SKILL_{clean or 'K2P'}"


def write(motion: KeyframeMotion, path: Path, opts: WriteOptions) -> Mapping[Path, str]:
    if motion.execution is not Execution.PCONTROL:
        warnings.warn(
            FormatWarning(
                path,
                None,
                f"the motion's execution is {motion.execution.value}; a UT skill "
                "runs with UT P-control, so it will move differently",
            ),
            stacklevel=3,
        )
    if any(ut_duration_s(f.duration_s) != f.duration_s for f in motion.frames):
        warnings.warn(
            FormatWarning(
                path, None, "some frame durations are no whole number of 20 ms cycles; the UT runtime rounds them up"
            ),
            stacklevel=3,
        )
    name = skill_name_for(motion)
    prefix = re.sub(r"^SKILL_", "", name).lower() or "k2p"
    params: list[tuple[str, str]] = []
    order = {n: i for i, n in enumerate(motion.joint_names)}

    def val(text: str, key: str) -> str:
        if opts.params_path is None:
            return text
        params.append((key, text))
        return f"${key}"

    out = ["# UT Austin Villa skill written by k2p. Time is in seconds, angles in degrees."]
    if motion.source:
        out.append(f"# from {' '.join(motion.source.split())}")
    out.append(f"# robot type {motion.robot_type}; execution UT P-control")
    if opts.params_path is not None:
        out.append(f"# values in parameter file {opts.params_path.name}")
    out += ["", f"STARTSKILL {name}", ""]
    for i, frame in enumerate(motion.frames):
        out += [f"# State {i}", "STARTSTATE"]
        if frame.scales:
            items = " ".join(
                f"{UT_NAME_OF[j]} {val(repr(frame.scales[j]), f'{prefix}_s{i}_{j}')}"
                for j in sorted(frame.scales, key=order.__getitem__)
            )
            out.append(f"setscale {items} end")
        if frame.targets_rad:
            items = " ".join(
                f"{UT_NAME_OF[j]} {val(degrees_text(frame.targets_rad[j]), f'{prefix}_{i}_{j}')}"
                for j in sorted(frame.targets_rad, key=order.__getitem__)
            )
            out.append(f"settar {items} end")
        out += [f"wait {val(repr(frame.duration_s), f'{prefix}_w{i}')} end", "ENDSTATE", ""]
    out += ["ENDSKILL", ""]
    files: dict[Path, str] = {}
    if opts.params_path is not None:
        header = [f"# parameters of {name} ({path.name}), written by k2p: name<TAB>value"]
        files[opts.params_path] = "\n".join(header + [f"{k}\t{v}" for k, v in params]) + "\n"
    files[path] = "\n".join(out)
    if len(files[path].encode("utf-8")) > 65536:
        warnings.warn(
            FormatWarning(
                path,
                None,
                "the skill file is larger than 64 KiB, which UT agents fail to read whole (skills/skill.cc buffer)",
            ),
            stacklevel=3,
        )
    return files


def sniff(data: bytes) -> bool:
    text = data[:65536].decode("utf-8", "replace")
    return re.search(r"^\s*STARTSKILL\s", text, re.M) is not None


SPEC = FormatSpec(
    name="ut",
    description="UT Austin Villa skill (.skl) + parameter files",
    extensions=(".skl",),
    read=read,
    write=write,
    sniff=sniff,
    uses_params=True,
)
