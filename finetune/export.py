"""A fine-tuned kick for other runtimes: ONNX (normalisation inside the graph) and 50 Hz keyframes.

* ONNX: ``input`` (B, n_obs) [the observation vector of observation.py] -> ``output`` (B, n_action)
  [the action mean: joint targets in rad, then speed fractions for ``angle_speed``]; the run's
  config, kick length and command law are in the metadata (``k2p_finetune_config``,
  ``k2p_finetune_kick_cycles``).
* Keyframes: the deterministic kick is run once in the kick world with the ball on its spot and
  each cycle's target becomes a one-cycle frame, under the player's runtime that equals the run's
  command law (``reach`` frames for ``reach``, ``pcontrol`` frames for ``pcontrol``), so the
  keyframe player sends the policy's commands (exactly so for phase observations, whose actions do
  not depend on the state). ``angle_speed`` has no keyframe runtime.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from k2p.imitation.onnx_export import export_module_onnx
from k2p.motion.errors import ConfigError
from k2p.motion.joints import joint_names
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion

from .checkpoint import Checkpoint
from .model import DeterministicActor
from .policy import FinetunedPolicy
from .worlds import robot_world

CONFIG_KEY = "k2p_finetune_config"
KICK_CYCLES_KEY = "k2p_finetune_kick_cycles"


def export_onnx(ckpt: Checkpoint, path: str | Path) -> None:
    spec = ckpt.model.spec
    doc = (
        f"k2p fine-tuned kick, robot type {ckpt.config.world.robot_type}, obs {ckpt.config.obs}, action "
        f"{ckpt.config.action}: input (batch, {spec.obs_size}) -> output (batch, {spec.action_size}) [joint targets "
        f"rad in order {' '.join(joint_names(ckpt.config.world.robot_type))}]; normalisation inside"
    )
    meta = {CONFIG_KEY: ckpt.config.to_json(), KICK_CYCLES_KEY: json.dumps(ckpt.reference.kick_cycles)}
    export_module_onnx(DeterministicActor(ckpt.model), spec.obs_size, path, doc, meta)


def to_motion(ckpt: Checkpoint, name: str = "finetuned", source: str = "") -> KeyframeMotion:
    runtimes = {"reach": Execution.REACH, "pcontrol": Execution.PCONTROL}
    if ckpt.config.action not in runtimes:
        raise ConfigError(f"a kick with action {ckpt.config.action!r} has no keyframe runtime; export it as ONNX")
    world = robot_world(ckpt.config.world.robot_type).make(ckpt.config.world)
    policy = FinetunedPolicy(ckpt)
    obs = world.reset(ball_offset_m=(0.0, 0.0))
    policy.reset(obs)
    names = world.joint_names
    frames = []
    for _ in range(ckpt.reference.kick_cycles):
        action = policy.act(obs)
        frames.append(
            Keyframe(0.02, dict(zip(names, (float(v) for v in np.asarray(action.q_target_rad)), strict=True)))
        )
        obs = world.step(action)
    return KeyframeMotion(
        tuple(frames),
        robot_type=ckpt.config.world.robot_type,
        execution=runtimes[ckpt.config.action],
        name=name,
        source=source,
    )
