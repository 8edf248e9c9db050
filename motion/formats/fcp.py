"""FC Portugal slot behaviours (``behaviors/slot/rN/*.xml``, keyframe-formats.md §2).

``<behavior>`` holds ``<slot delta="s">`` elements, each with ``<move id="0..23" angle="deg"/>``
in FCP's symmetrised sign convention (``aliases.FCP_FLIPPED`` negated). Each slot becomes one
frame of ``delta`` seconds with execution ``reach`` (linear from the slot's start, arriving at
its end). The robot type comes from the ``rN`` folder (``common/`` and elsewhere: 0, or
``--robot-type``); ids 22/23 (toes) exist on type 4 only. Parsed with defusedxml.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping
from pathlib import Path
from xml.sax import SAXParseException
from xml.sax.handler import ContentHandler
from xml.sax.saxutils import quoteattr
from xml.sax.xmlreader import Locator

import defusedxml.sax
from defusedxml import DefusedXmlException

from ..errors import FormatError, exception_reason
from ..keyframe import Execution, Keyframe, KeyframeMotion
from .aliases import FCP_FLIPPED, FCP_ID_OF, FCP_INDEX
from .common import (
    FormatSpec,
    FormatWarning,
    ReadOptions,
    WriteOptions,
    decode_text,
    degrees_text,
    drop_warning,
    has_joint,
    parse_number,
    pick_robot_type,
    robot_type_from_header,
    robot_type_from_name,
    target_rad,
)

WRITTEN_BY = " (written by k2p)"
"""The end of the description k2p writes; the reader takes the motion's name from the rest."""


class _Handler(ContentHandler):
    def __init__(self, path: Path, robot_type: int, strict: bool) -> None:
        super().__init__()
        self.path, self.robot_type, self.strict = path, robot_type, strict
        self.depth = 0
        self.frames: list[Keyframe] = []
        self.slot: dict | None = None
        self.dropped: dict[str, list[int | None]] = {}
        self.root_seen = False
        self._where: Locator | None = None

    def setDocumentLocator(self, locator: Locator) -> None:
        self._where = locator
        self.description = ""

    def _line(self) -> int | None:
        return self._where.getLineNumber() if self._where is not None else None

    def _fail(self, message: str, expected: str) -> None:
        raise FormatError(self.path, self._line(), message, expected)

    def startElement(self, name, attrs) -> None:
        self.depth += 1
        line = self._line()
        if self.depth == 1:
            if name != "behavior":
                self._fail(f"root element is <{name}>", "<behavior>")
            self.root_seen = True
            self.description = attrs.get("description", "")
        elif self.depth == 2:
            if name != "slot":
                self._fail(f"<{name}> inside <behavior>", "only <slot delta=...> elements")
            if "delta" not in attrs:
                self._fail("<slot> without delta", '<slot delta="seconds">')
            delta = parse_number(attrs["delta"], self.path, line, "slot delta")
            if delta <= 0:
                self._fail(f"slot delta {delta!r} is not positive", "a duration > 0 seconds")
            self.slot = {"delta": delta, "line": line, "targets": {}}
        elif self.depth == 3:
            if name != "move":
                self._fail(f"<{name}> inside <slot>", '<move id="0..23" angle="deg"/>')
            if "id" not in attrs or "angle" not in attrs:
                self._fail("<move> without id or angle", '<move id="0..23" angle="deg"/>')
            ident = attrs["id"].strip()
            if not re.fullmatch(r"\d{1,2}", ident) or int(ident) >= len(FCP_INDEX):
                self._fail(f"move id {ident[:20]!r} is not a joint index", "an id 0..23")
            joint = FCP_INDEX[int(ident)]
            assert self.slot is not None  # depth 3 lies inside a <slot>, which set it
            value = parse_number(attrs["angle"], self.path, line, f"angle of id {ident}")
            if not has_joint(self.robot_type, joint):
                self.dropped.setdefault(f"id {ident} ({joint})", []).append(line)
                return
            if joint in self.slot["targets"]:
                self._fail(f"id {ident} is listed twice in this slot", "each id at most once per slot")
            raw = -value if joint in FCP_FLIPPED else value
            self.slot["targets"][joint] = target_rad(joint, raw, self.robot_type, self.path, line, self.strict)
        else:
            self._fail(f"<{name}> inside <move>", "<move> elements without children")

    def endElement(self, name) -> None:
        if self.depth == 2 and self.slot is not None:
            s = self.slot
            self.frames.append(Keyframe(s["delta"], s["targets"], source_line=s["line"]))
            self.slot = None
        self.depth -= 1

    def characters(self, content) -> None:
        if content.strip():
            self._fail(f"text {content.strip()[:20]!r} in the behaviour", "only elements and comments")


def read(data: bytes, path: Path, opts: ReadOptions) -> KeyframeMotion:
    text = decode_text(data, path)  # same encoding rules as every reader
    robot_type = pick_robot_type(opts, robot_type_from_header(text), robot_type_from_name(path))
    handler = _Handler(path, robot_type, opts.strict)
    try:
        defusedxml.sax.parseString(data, handler, forbid_dtd=True)
    except SAXParseException as exc:
        raise FormatError(path, exc.getLineNumber(), f"bad XML: {exc.getMessage()}", "a well-formed XML file") from None
    except DefusedXmlException as exc:
        raise FormatError(
            path, None, f"refused XML ({exception_reason(exc)})", "plain XML without DTD or entities"
        ) from None
    except (LookupError, UnicodeError) as exc:  # e.g. encoding="utf-nan" in the declaration
        raise FormatError(path, 1, f"bad XML encoding ({exc})", 'encoding="utf-8"') from None
    if not handler.root_seen:
        raise FormatError(path, None, "no <behavior> element", "an FCP slot behaviour")
    if not handler.frames:
        raise FormatError(path, None, "the behaviour has no slots", "at least one <slot>")
    drop_warning(path, handler.dropped, f"toe ids 22/23 exist only on type 4 (this is type {robot_type})")
    name = handler.description.removesuffix(WRITTEN_BY) if handler.description.endswith(WRITTEN_BY) else ""
    return KeyframeMotion(
        tuple(handler.frames), robot_type, Execution.REACH, name or path.name.split(".")[0], source=f"{path} (fcp)"
    )


def write(motion: KeyframeMotion, path: Path, opts: WriteOptions) -> Mapping[Path, str]:
    if motion.execution is not Execution.REACH:
        warnings.warn(
            FormatWarning(
                path,
                None,
                f"the motion's execution is {motion.execution.value}; FCP slots "
                "reach each target linearly at the slot's end, so it will move differently",
            ),
            stacklevel=3,
        )
    if any(f.scales for f in motion.frames):
        warnings.warn(FormatWarning(path, None, "FCP slots have no gain scales; the scales are dropped"), stacklevel=3)
    head = any(j.startswith("h") for f in motion.frames for j in f.targets_rad)
    description = quoteattr(f"{motion.name or path.stem}{WRITTEN_BY}")
    out = ['<?xml version="1.0" encoding="utf-8"?>']
    if motion.source:
        out.append(f"<!-- from {' '.join(motion.source.split()).replace('--', '- -')} -->")
    out.append(f"<!-- robot type {motion.robot_type}; FCP sign convention (rlj2 rlj6 raj2 laj3 laj4 negated) -->")
    out.append(f'<behavior description={description} auto_head="{0 if head else 1}">')
    for frame in motion.frames:
        out.append(f'    <slot delta="{frame.duration_s!r}">')
        for joint in sorted(frame.targets_rad, key=FCP_ID_OF.__getitem__):
            text = degrees_text(frame.targets_rad[joint])
            if joint in FCP_FLIPPED:
                text = text[1:] if text.startswith("-") else "-" + text
            out.append(f'        <move id="{FCP_ID_OF[joint]}" angle="{text}"/>')
        out.append("    </slot>")
    out.append("</behavior>")
    return {path: "\n".join(out) + "\n"}


def sniff(data: bytes) -> bool:
    return b"<behavior" in data[:4096] and b"<slot" in data


SPEC = FormatSpec(
    name="fcp",
    description="FC Portugal slot behaviour (.xml)",
    extensions=(".xml",),
    read=read,
    write=write,
    sniff=sniff,
)
