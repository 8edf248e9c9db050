"""JointCorrespondence: which source joint drives each target joint (sign and offset allowed).

The posture a retarget starts from, and pulls the redundant joints towards, is the source pose
mapped joint by joint: ``q_target[j] = sign * q_source[src] + offset``. Target joints without a
source joint take the target robot's neutral angle (type 4's toes from a type-0 kick: 0).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..errors import ConfigError
from .model import RobotModelAdapter


@dataclass(frozen=True)
class JointLink:
    source: str
    sign: float = 1.0
    offset_rad: float = 0.0


@dataclass(frozen=True)
class JointCorrespondence:
    """Target joint name -> `JointLink` (source joint, sign, offset)."""

    links: Mapping[str, JointLink]

    def __post_init__(self) -> None:
        object.__setattr__(self, "links", MappingProxyType(dict(self.links)))
        for name, link in self.links.items():
            if link.sign not in (1.0, -1.0):
                raise ConfigError(f"joint {name}: sign must be +1 or -1, got {link.sign!r}")

    @classmethod
    def by_name(cls, source: RobotModelAdapter, target: RobotModelAdapter) -> JointCorrespondence:
        """Same-named joints correspond (every pair of Nao types)."""
        common = set(source.joint_names)
        return cls({n: JointLink(n) for n in target.joint_names if n in common})

    def check(self, source: RobotModelAdapter, target: RobotModelAdapter) -> None:
        for name, link in self.links.items():
            if name not in target.joint_names:
                raise ConfigError(
                    f"correspondence names target joint {name!r}; {target.name} has: {' '.join(target.joint_names)}"
                )
            if link.source not in source.joint_names:
                raise ConfigError(
                    f"correspondence names source joint {link.source!r}; {source.name} has: "
                    f"{' '.join(source.joint_names)}"
                )

    def map(self, q_source_rad: np.ndarray, source: RobotModelAdapter, target: RobotModelAdapter) -> np.ndarray:
        """(T, Js) source angles -> (T, Jt) target angles (neutral where unlinked)."""
        q_source_rad = np.atleast_2d(q_source_rad)
        out = np.tile(target.neutral_q_rad, (q_source_rad.shape[0], 1))
        src_index = {n: i for i, n in enumerate(source.joint_names)}
        for j, name in enumerate(target.joint_names):
            link = self.links.get(name)
            if link is not None:
                out[:, j] = link.sign * q_source_rad[:, src_index[link.source]] + link.offset_rad
        return out
