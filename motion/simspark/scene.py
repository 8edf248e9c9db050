"""The monitor's scene graph, reduced to what a kick needs: the ball and one robot's bodies.

A monitor message is three expressions: the game state, a header ``(RSG 0 1)`` (full scene) or
``(RDS 0 1)`` (changes only), and the node list (reference/simspark-logs.md §2). A full scene
fixes the tree: the ball is the top-level transform whose mesh is ``soccerball.obj``; a robot is
a top-level transform holding a ``naobody<T>.obj`` mesh, and its child transforms are its
bodies in the server's import order (``PART_NAMES``). A delta repeats every node in the same
order, with ``(SLT …)`` only where a matrix entry changed by more than 0.005 since it was last
sent, so delta positions lag by up to 5 mm; ``(reqfullstate)`` makes the next message exact.

``(SLT m0 … m15)`` is a column-major 4×4 (salt::Matrix): columns are the body's X (right),
Y (forward) and Z (up) axes and its position, in the parent's frame; field frame metres, z up.
Frames here stay the server's: ``frames.py`` turns a torso matrix into our torso pose.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..errors import ServerError
from .wire import Sexp, number, parse_sexp

PART_NAMES_22: tuple[str, ...] = (
    "torso",
    "neck",
    "head",
    "rshoulder",
    "rupperarm",
    "relbow",
    "rlowerarm",
    "lshoulder",
    "lupperarm",
    "lelbow",
    "llowerarm",
    "rhip1",
    "rhip2",
    "rthigh",
    "rshank",
    "rankle",
    "rfoot",
    "lhip1",
    "lhip2",
    "lthigh",
    "lshank",
    "lankle",
    "lfoot",
)
"""The robot's bodies in the order of its child transforms (types 0-3)."""
PART_NAMES_24: tuple[str, ...] = PART_NAMES_22[:17] + ("rtoe",) + PART_NAMES_22[17:] + ("ltoe",)
"""Type 4: each foot is followed by its toe."""


_SLT = re.compile(r"\(SLT ([^()]*)\)")
_TIME = re.compile(r"\(time ([^()\s]+)\)")
_PLAY_MODE = re.compile(r"\(play_mode ([^()\s]+)\)")


def part_names(robot_type: int) -> tuple[str, ...]:
    return PART_NAMES_24 if robot_type == 4 else PART_NAMES_22


@dataclass(frozen=True)
class Snapshot:
    """The scene as one monitor message left it."""

    full: bool
    """True for a full scene (exact positions), False for a delta (positions may lag 5 mm)."""
    game_time_s: float | None
    play_mode: int | None
    """Index into the server's play-mode list (``SceneGraph.play_modes``)."""
    ball_world_ss: np.ndarray | None
    """The ball's 4×4 transform (field frame), None before a full scene showed a ball."""
    robot_parts: dict[str, np.ndarray]
    """4×4 transform (field frame) of each body of the first robot (empty before one connected)."""


class SceneGraph:
    """Keeps the transforms of the ball and the first robot across full and delta messages.

    ``update(text)`` applies one monitor message and returns a ``Snapshot``. Deltas that do not
    match the tree of the last full scene (a robot just connected or left) are ignored until
    the next full scene."""

    def __init__(self) -> None:
        self.play_modes: tuple[str, ...] = ()
        self._shape: tuple[int, ...] | None = None
        self._ball_index: int | None = None
        self._robot_index: int | None = None
        self._robot_parts = 0
        self._local: dict[tuple[int, ...], np.ndarray] = {}
        self._game_time: float | None = None
        self._play_mode: int | None = None
        self._slt_ordinals: dict[tuple[int, ...], int] = {}
        self._slt_count = 0

    def update(self, text: str) -> Snapshot:
        if self._slt_ordinals and text.find("(RSG", 0, 4096) >= 0 and self._fast_full(text):
            return self.snapshot(True)
        exprs = parse_sexp(text, "monitor message")
        if not exprs or not isinstance(exprs[0], list):
            raise ServerError(f"malformed monitor message from the server: no game state list in {text[:60]!r}")
        self._game_state(exprs[0])
        full = False
        if len(exprs) >= 3 and isinstance(exprs[1], list) and exprs[1][:1] in (["RSG"], ["RDS"]):
            nodes = [n for n in exprs[2] if isinstance(n, list) and _is_node(n)] if isinstance(exprs[2], list) else []
            if exprs[1][0] == "RSG":
                self._full(nodes)
                full = True
            else:
                self._delta(nodes)
        return self.snapshot(full)

    def snapshot(self, full: bool = False) -> Snapshot:
        ball = self._local.get((self._ball_index,)) if self._ball_index is not None else None
        parts: dict[str, np.ndarray] = {}
        if self._robot_index is not None:
            root = self._local[(self._robot_index,)]
            names = PART_NAMES_24 if self._robot_parts == len(PART_NAMES_24) else PART_NAMES_22
            for k, name in enumerate(names):
                parts[name] = root @ self._local[(self._robot_index, k)]
        return Snapshot(full, self._game_time, self._play_mode, None if ball is None else ball.copy(), parts)

    # ---- the game state ----------------------------------------------------------------------

    def _game_state(self, items: list[Sexp]) -> None:
        for item in items:
            if not isinstance(item, list) or len(item) < 2:
                continue
            if item[0] == "time":
                self._game_time = number(item[1], "monitor time")
            elif item[0] == "play_mode":
                self._play_mode = int(number(item[1], "monitor play mode"))
            elif item[0] == "play_modes":
                self.play_modes = tuple(str(m) for m in item[1:])

    def _fast_full(self, text: str) -> bool:
        """A full scene of the tree we know, read without building it: the k-th ``(SLT …)`` in
        the text is the k-th transform in depth-first order (~10x faster than parsing; it is
        every cycle's work). False when the number of transforms differs (a robot came or left)."""
        slts = _SLT.findall(text)
        if len(slts) != self._slt_count:
            return False
        for key, k in self._slt_ordinals.items():
            values = slts[k].split()
            if len(values) != 16:
                return False
            try:
                self._local[key] = np.array(values, dtype=float).reshape(4, 4).T
            except ValueError:
                raise ServerError(f"malformed monitor message from the server: (SLT {slts[k][:60]}…)") from None
        time_match = _TIME.search(text)
        if time_match:
            self._game_time = number(time_match.group(1), "monitor time")
        mode_match = _PLAY_MODE.search(text)
        if mode_match:
            self._play_mode = int(number(mode_match.group(1), "monitor play mode"))
        return True

    # ---- full scene -------------------------------------------------------------------------

    def _full(self, nodes: list[list[Sexp]]) -> None:
        self._local.clear()
        self._slt_ordinals = {}
        self._ball_index = self._robot_index = None
        self._shape = tuple(_count_nodes(n) for n in nodes)
        for i, node in enumerate(nodes):
            slt = _slt(node)
            if slt is None:
                continue
            if self._ball_index is None and _holds_mesh(node, "soccerball"):
                self._ball_index = i
                self._local[(i,)] = slt
            elif self._robot_index is None and _holds_mesh(node, "naobody"):
                children = [c for c in _child_nodes(node)]
                if len(children) not in (len(PART_NAMES_22), len(PART_NAMES_24)):
                    raise ServerError(f"the server's robot has {len(children)} bodies, expected 23 or 25 (a 0.7.x Nao)")
                self._robot_index = i
                self._robot_parts = len(children)
                self._local[(i,)] = slt
                for k, child in enumerate(children):
                    child_slt = _slt(child)
                    if child_slt is None:
                        raise ServerError("malformed monitor message from the server: a robot body without (SLT …)")
                    self._local[(i, k)] = child_slt
        ordinals: dict[tuple[int, ...], int] = {}
        counter = 0

        def walk(node: list[Sexp], key: tuple[int, ...]) -> None:
            """Depth-first, as the server writes the scene; ``key`` = (top-level index, child
            index) down to the robot's bodies, () below."""
            nonlocal counter
            if _slt(node) is not None:
                if key in self._local:
                    ordinals[key] = counter
                counter += 1
            for k, child in enumerate(_child_nodes(node)):
                walk(child, key + (k,) if len(key) == 1 else ())

        for i, node in enumerate(nodes):
            walk(node, (i,))
        self._slt_ordinals = ordinals if len(ordinals) == len(self._local) else {}
        self._slt_count = counter

    # ---- delta --------------------------------------------------------------------------------

    def _delta(self, nodes: list[list[Sexp]]) -> None:
        if self._shape is None or tuple(_count_nodes(n) for n in nodes) != self._shape:
            return  # not the tree we know: wait for the next full scene
        for key in list(self._local):
            node = nodes[key[0]]
            if len(key) == 2:
                node = _child_nodes(node)[key[1]]
            slt = _slt(node)
            if slt is not None:
                self._local[key] = slt


def _is_node(expr: Sexp) -> bool:
    return isinstance(expr, list) and bool(expr) and expr[0] == "nd"


def _child_nodes(node: list[Sexp]) -> list[list[Sexp]]:
    return [c for c in node[1:] if _is_node(c)]  # type: ignore[misc]


def _count_nodes(node: list[Sexp]) -> int:
    return 1 + sum(_count_nodes(c) for c in _child_nodes(node))


def _slt(node: list[Sexp]) -> np.ndarray | None:
    for item in node[1:]:
        if isinstance(item, list) and item and item[0] == "SLT":
            if len(item) != 17:
                raise ServerError(
                    f"malformed monitor message from the server: (SLT …) with {len(item) - 1} numbers, expected 16"
                )
            m = np.array([number(x, "SLT entry") for x in item[1:]]).reshape(4, 4).T  # column-major
            return m
    return None


def _holds_mesh(node: list[Sexp], stem: str) -> bool:
    """Does this subtree load a mesh whose file name contains ``stem``?"""
    for item in node[1:]:
        if isinstance(item, list) and item:
            if item[0] == "load" and len(item) > 1 and isinstance(item[1], str) and stem in item[1]:
                return True
            if item[0] == "nd" and _holds_mesh(item, stem):
                return True
    return False
