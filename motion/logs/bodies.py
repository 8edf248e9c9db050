"""Which scene nodes are robots and balls: side, number, body type and the part transforms.

A robot is a top-level transform whose subtree holds a ``naobody<T>.obj`` mesh; its part
transforms are its direct transform children, in the rsg import order (`ss_part_order`). The
server replaces ``matLeft``/``matRight`` and ``matNum<N>`` in the robot's materials once the
agent has sent ``init`` (reference/simspark-logs.md §3). The body type is the digit of the
body mesh (``naobody3.obj``); pre-hetero meshes (``naobody.obj``) mean type 0, or type 4 when
the robot has toes (25 parts). The ball is the transform holding ``soccerball.obj`` (or, in the
SPL scene, the orange unit sphere).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..joints import check_robot_type
from ..simspark.scene import part_names
from .scene import Node

_BODY_MESH = re.compile(r"(?:^|/)naobody(\d?)\.obj$")
_NUM = re.compile(r"^matNum(\d+)$")
SIDES = ("left", "right")


def ss_part_order(robot_type: int) -> tuple[str, ...]:
    """The body names of the part transforms, in the order the server emits them (the SimSpark
    client's table, `motion/simspark/scene.py`)."""
    return part_names(check_robot_type(robot_type))


@dataclass(frozen=True)
class RobotNode:
    """A robot found in a scene: who it is and its nodes (valid until the next RSG)."""

    side: str
    """``left``, ``right``, or ``?`` before the agent's init."""
    unum: int
    """Uniform number, 0 before init."""
    robot_type: int
    type_source: str
    """How the type was found: ``mesh naobody3.obj`` or ``pre-hetero mesh, 25 parts``."""
    root: Node
    parts: tuple[Node, ...]

    @property
    def key(self) -> tuple[str, int]:
        return (self.side, self.unum)


@dataclass(frozen=True)
class SceneIndex:
    """The robots and the ball of one scene, plus what could not be understood."""

    robots: tuple[RobotNode, ...]
    ball_path: tuple[Node, ...] | None
    """Transforms from the top level down to the ball's, or None without a ball."""
    problems: tuple[str, ...]


def index_scene(root: Node) -> SceneIndex:
    robots: list[RobotNode] = []
    problems: list[str] = []
    ball: tuple[Node, ...] | None = None
    for top in root.children:
        meshes = top.meshes()
        body = next((m for m in meshes if m.kind == "StaticMesh" and _BODY_MESH.search(m.mesh)), None)
        if body is not None:
            robot = _robot(top, body, meshes)
            if isinstance(robot, str):
                problems.append(robot)
            else:
                robots.append(robot)
        elif ball is None:
            ball = _ball_path(top)
    keys = [r.key for r in robots]
    for key in {k for k in keys if keys.count(k) > 1 and k[0] != "?"}:
        problems.append(f"two robots are {key[0]} #{key[1]}; keeping the first")
    seen: set[tuple[str, int]] = set()
    unique = []
    for i, r in enumerate(robots):
        if r.key[0] == "?":  # not initialised yet: tell them apart by scene position
            r = RobotNode("?", i, r.robot_type, r.type_source, r.root, r.parts)
        if r.key not in seen:
            seen.add(r.key)
            unique.append(r)
    return SceneIndex(tuple(unique), ball, tuple(problems))


def _robot(top: Node, body: Node, meshes: list[Node]) -> RobotNode | str:
    parts = tuple(c for c in top.children if c.kind == "TRF")
    digit = _BODY_MESH.search(body.mesh).group(1)  # type: ignore[union-attr]
    if digit:
        robot_type = int(digit)
        if robot_type > 4:
            return f"robot with body mesh {body.mesh}: type {robot_type} does not exist (0-4)"
        source = f"mesh {body.mesh.rsplit('/', 1)[-1]}"
    else:
        robot_type = 4 if len(parts) == 25 else 0
        source = f"pre-hetero mesh, {len(parts)} parts"
    expected = len(ss_part_order(robot_type))
    if len(parts) != expected:
        return f"robot with {body.mesh}: {len(parts)} part transforms, a type-{robot_type} Nao has {expected}"
    materials = {m for n in meshes for m in n.materials}
    side = "left" if "matLeft" in materials else "right" if "matRight" in materials else "?"
    nums = sorted(int(x.group(1)) for x in map(_NUM.match, materials) if x)
    unum = nums[0] if nums and side != "?" else 0
    return RobotNode(side, unum, robot_type, source, top, parts)


def _ball_path(top: Node) -> tuple[Node, ...] | None:
    def find(node: Node, path: tuple[Node, ...]) -> tuple[Node, ...] | None:
        if node.kind == "TRF":
            path = path + (node,)
        for c in node.children:
            if c.kind == "StaticMesh" and c.mesh.endswith("soccerball.obj"):
                return path
            if c.kind == "SMN" and c.mesh == "StdUnitSphere" and "matOrange" in c.materials:
                return path
            found = find(c, path)
            if found:
                return found
        return None

    return find(top, ())
