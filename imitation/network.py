"""The cloning network: time (or phase) in, joint angles and an "ended" flag out.

As published: Dense 75 LeakyReLU, Dense 50 LeakyReLU, Dense J+1 linear (22 joints + the flag for
body types 0-3, 24 + 1 for type 4), 5,123 parameters for the 23-output net. Normalisation lives
inside the module as buffers (not parameters, so the count stays the published one, and an ONNX
export carries it in the graph):

* input ``time``: t [s] is clamped to the motion's [0, duration] and mapped to [-1, 1];
* input ``phase``: phase in [0, 1] is clamped and mapped to [-1, 1];
* input ``state`` (the comparison variant): time as above plus the measured joint angles and
  velocities, centred on the dataset's means and divided by the largest spread of their group
  (angles, velocities); it predicts the angles ``STATE_LOOKAHEAD_CYCLES`` control cycles ahead
  instead of at t (a net that sees q(t) and must output q(t) learns identity), the pose a
  command sent at t reaches under the server's delay.

The first J outputs are joint angles [rad] (offset and scale buffers undo the output
normalisation), the last is the ended flag (0 running, 1 ended; > 0.5 ends the motion).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass

import torch
from torch import nn

from k2p.motion.errors import ConfigError
from k2p.motion.joints import CYCLE_S, RobotId, check_robot, joint_names

INPUT_KINDS: tuple[str, ...] = ("time", "phase", "state")
PUBLISHED_HIDDEN: tuple[int, ...] = (75, 50)
STATE_LOOKAHEAD_CYCLES: int = 2


@dataclass(frozen=True)
class CloneConfig:
    """Everything needed to rebuild a clone network (saved as JSON in its checkpoint)."""

    robot_type: RobotId
    duration_s: float
    """Length of the cloned motion [s]; time inputs are clamped to [0, duration_s]."""
    input: str = "time"
    """``time``, ``phase`` or ``state`` (time + measured q and qd); see the module docstring."""
    hidden: tuple[int, ...] = PUBLISHED_HIDDEN
    negative_slope: float = 0.01
    """LeakyReLU slope for x < 0 (Keras' default is 0.3, torch's 0.01)."""
    cycle_s: float = CYCLE_S
    """Control cycle [s]: the look-ahead of the ``state`` variant and the policy's step."""
    source: str = ""
    """The dataset (or motion) this net was cloned from, for provenance."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "robot_type", check_robot(self.robot_type))
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        if self.input not in INPUT_KINDS:
            raise ConfigError(f"clone input {self.input!r} is not known; valid: {', '.join(INPUT_KINDS)}")
        if not (self.duration_s > 0):
            raise ConfigError(f"duration_s must be positive, got {self.duration_s!r}")
        if not self.hidden or any(h < 1 for h in self.hidden):
            raise ConfigError(f"hidden layer sizes must be positive integers, got {self.hidden!r}")
        if not (0 <= self.negative_slope < 1):
            raise ConfigError(f"negative_slope must be in [0, 1), got {self.negative_slope!r}")
        if not (self.cycle_s > 0):
            raise ConfigError(f"cycle_s must be positive, got {self.cycle_s!r}")

    @property
    def joint_names(self) -> tuple[str, ...]:
        return joint_names(self.robot_type)

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    @property
    def n_inputs(self) -> int:
        return 1 + 2 * self.n_joints if self.input == "state" else 1

    @property
    def n_outputs(self) -> int:
        return self.n_joints + 1

    def to_json(self) -> str:
        return json.dumps(asdict(self), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> CloneConfig:
        data = json.loads(text)
        if not isinstance(data, dict):
            raise ConfigError("clone config must be a JSON object")
        known = set(cls.__dataclass_fields__)
        unknown = set(data) - known
        if unknown:
            raise ConfigError(
                f"clone config has unknown field(s) {', '.join(sorted(unknown))}; valid: {', '.join(sorted(known))}"
            )
        if "hidden" in data:
            data["hidden"] = tuple(data["hidden"])
        try:
            return cls(**data)
        except TypeError as exc:
            raise ConfigError(f"clone config is incomplete: {exc}") from None


class CloneNet(nn.Module):
    """The MLP with its normalisation. ``forward(x)``: x (B, n_inputs) raw units (s, or phase,
    then rad and rad/s for the state variant) -> (B, J + 1): joint angles [rad] and the flag."""

    def __init__(self, config: CloneConfig) -> None:
        super().__init__()
        self.config = config
        sizes = (config.n_inputs, *config.hidden)
        layers: list[nn.Module] = []
        for a, b in zip(sizes[:-1], sizes[1:], strict=True):
            layers += [nn.Linear(a, b), nn.LeakyReLU(config.negative_slope)]
        layers.append(nn.Linear(sizes[-1], config.n_outputs))
        self.mlp = nn.Sequential(*layers)
        j = config.n_joints
        n_in = config.n_inputs
        # Input x_norm = (clamp(x, lo, hi) - offset) / scale; output q = offset + scale * y.
        # The clamp bounds are +-inf for the state inputs.
        lo = torch.full((n_in,), -torch.inf)
        hi = torch.full((n_in,), torch.inf)
        in_offset = torch.zeros(n_in)
        in_scale = torch.ones(n_in)
        span = config.duration_s if config.input != "phase" else 1.0
        lo[0], hi[0] = 0.0, span
        in_offset[0], in_scale[0] = span / 2, span / 2
        self.register_buffer("in_lo", lo)
        self.register_buffer("in_hi", hi)
        self.register_buffer("in_offset", in_offset)
        self.register_buffer("in_scale", in_scale)
        self.register_buffer("out_offset", torch.zeros(j + 1))
        self.register_buffer("out_scale", torch.ones(j + 1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = torch.minimum(torch.maximum(x, self.in_lo), self.in_hi)
        y = self.mlp((x - self.in_offset) / self.in_scale)
        return self.out_offset + self.out_scale * y

    @torch.no_grad()
    def set_normalisation(
        self,
        state_mean: torch.Tensor | None,
        state_std: torch.Tensor | None,
        q_mean_rad: torch.Tensor,
        q_scale_rad: torch.Tensor,
    ) -> None:
        """Set the data statistics (state inputs' mean and spread, output offsets and scales)."""
        j = self.config.n_joints
        if self.config.input == "state":
            if state_mean is None or state_std is None:
                raise ConfigError("the state variant needs the mean and spread of q and qd")
            self.in_offset[1:] = state_mean
            self.in_scale[1:] = state_std.clamp_min(1e-3)
        self.out_offset[:j] = q_mean_rad
        self.out_scale[:j] = q_scale_rad.clamp_min(1e-3)

    def n_parameters(self) -> int:
        return sum(p.numel() for p in self.parameters())


def split_output(y: torch.Tensor, n_joints: int) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, J + 1) -> joint angles (B, J) [rad], ended flag (B,)."""
    return y[..., :n_joints], y[..., n_joints]
