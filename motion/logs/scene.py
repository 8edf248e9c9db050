"""The monitor's scene graph: built from a full RSG message, updated in place by RDS deltas.

Node kinds as the server writes them (reference/simspark-logs.md §2.2): ``TRF`` transforms carry
a local 4x4 matrix, sent as ``(SLT m0 ... m15)`` in column-major order; ``StaticMesh`` and
``SMN`` nodes carry a mesh name, materials and visibility; ``Light`` nodes nothing we use. An
RDS repeats every node in the RSG's order and nesting; a transform carries ``SLT`` only when
it changed, so an update is applied positionally, node by node. An RDS whose tree does not
match the current scene (a robot joined or left without a full message) raises
`SceneShapeError`; the caller skips such deltas until the next RSG.
"""

from __future__ import annotations

import numpy as np

from .reader import Expr

NODE_KINDS: tuple[str, ...] = ("TRF", "StaticMesh", "SMN", "Light", "BN")


class SceneError(ValueError):
    """A node the scene cannot hold (bad SLT, unknown node kind)."""


class SceneShapeError(SceneError):
    """An RDS whose nodes do not line up with the current scene."""


class Node:
    """One scene node. ``local`` is the 4x4 local transform (identity for non-transforms)."""

    __slots__ = ("kind", "local", "mesh", "materials", "visible", "children", "fresh")

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self.local = np.eye(4)
        self.mesh = ""
        self.materials: tuple[str, ...] = ()
        self.visible = True
        self.children: list[Node] = []
        self.fresh = True
        """Whether the last message (RSG, or RDS with an SLT) set this transform."""

    def walk(self):
        yield self
        for c in self.children:
            yield from c.walk()

    def meshes(self) -> list[Node]:
        return [n for n in self.walk() if n.kind in ("StaticMesh", "SMN")]


def slt_matrix(args: list) -> np.ndarray:
    """The 4x4 matrix of an ``SLT`` argument list (16 numbers, column-major)."""
    if len(args) != 16 or not all(isinstance(a, str) for a in args):
        raise SceneError(f"SLT needs 16 numbers, got {len(args)} item(s)")
    try:
        values = [float(a) for a in args]
    except ValueError:
        raise SceneError(f"SLT has a non-number among {' '.join(map(str, args))[:60]}") from None
    return np.array(values).reshape(4, 4).T


def build_scene(nodes: list[Expr]) -> Node:
    """The scene (an unnamed root holding the top-level nodes) of a full RSG node list."""
    root = Node("root")
    for expr in nodes:
        root.children.append(_build(expr))
    return root


def _build(expr: Expr) -> Node:
    if not isinstance(expr, list) or not expr or expr[0] != "nd":
        raise SceneError(f"expected a node (nd ...), got {_head(expr)}")
    kind = expr[1] if len(expr) > 1 and isinstance(expr[1], str) else "TRF"
    node = Node(kind)  # an unknown kind is kept (deltas stay aligned) and reported by `unknown_kinds`
    for item in expr[1:]:
        if isinstance(item, str):
            continue
        if item and item[0] == "nd":
            node.children.append(_build(item))
        else:
            _call(node, item)
    return node


def unknown_kinds(root: Node) -> list[str]:
    """Node kinds in the scene that the server does not write (reference/simspark-logs.md §2.2)."""
    return sorted({n.kind for n in root.walk() if n.kind not in NODE_KINDS and n is not root})


def apply_delta(root: Node, nodes: list[Expr]) -> None:
    """Apply an RDS node list to ``root`` in place (positionally)."""
    if len(nodes) != len(root.children):
        raise SceneShapeError(f"RDS has {len(nodes)} top-level nodes, the scene {len(root.children)}")
    for node in root.walk():
        node.fresh = False
    for node, expr in zip(root.children, nodes, strict=True):
        _update(node, expr)


def _update(node: Node, expr: Expr) -> None:
    if not isinstance(expr, list) or not expr or expr[0] != "nd":
        raise SceneShapeError(f"expected a node (nd ...), got {_head(expr)}")
    i = 0
    for item in expr[1:]:
        if isinstance(item, str):
            continue
        if item and item[0] == "nd":
            if i >= len(node.children):
                raise SceneShapeError(f"a {node.kind} node has more children in the RDS than {len(node.children)}")
            _update(node.children[i], item)
            i += 1
        else:
            _call(node, item)
    if i != len(node.children):
        raise SceneShapeError(f"a {node.kind} node has {i} children in the RDS, {len(node.children)} in the scene")


def _call(node: Node, item: Expr) -> None:
    """A method call inside a node: SLT, load, resetMaterials, sMat, setVisible (others ignored)."""
    if not item or not isinstance(item[0], str):
        return
    name, args = item[0], item[1:]
    if name == "SLT":
        m = slt_matrix(args)
        if np.all(np.isfinite(m)):  # the server sometimes sends nan (RoboViz ignores those too)
            node.local = m
            node.fresh = True
    elif name == "load" and args and isinstance(args[0], str):
        node.mesh = args[0]
    elif name == "resetMaterials":
        node.materials = tuple(a for a in args if isinstance(a, str))
    elif name == "sMat" and args and isinstance(args[0], str):
        node.materials = (args[0],)
    elif name == "setVisible" and args and isinstance(args[0], str):
        node.visible = args[0] not in ("0", "false")


def _head(expr) -> str:
    if isinstance(expr, str):
        return repr(expr[:20])
    if not expr:
        return "()"
    return f"({expr[0] if isinstance(expr[0], str) else '(...)'} ...)"
