"""FinetuneConfig: every number of a fine-tuning run, frozen and validated once.

A run is fully described by this config (saved as JSON in every checkpoint and in the run
folder) plus the clone it starts from: the world, the observation and action forms, the reward
terms, the PPO numbers and the sampling layout.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, fields, replace

from k2p.motion.errors import ConfigError
from k2p.motion.joints import actuation_kind
from k2p.motion.world.config import WorldConfig

from .worlds import check_simulator, world_config_from_dict

OBS_KINDS: tuple[str, ...] = ("phase", "ball", "state")
ACTION_KINDS: tuple[str, ...] = ("reach", "pcontrol", "angle_speed")
ACTORS: tuple[str, ...] = ("clone", "residual", "scratch", "curriculum")
REWARD_TERMS: tuple[str, ...] = ("rnr", "rrr", "lateral", "height", "fall", "backswing", "clearance")
REWARD_MODIFIERS: tuple[str, ...] = ("risd", "ret")
NOISE_KINDS: tuple[str, ...] = ("cycle", "episode")
CRITIC_KINDS: tuple[str, ...] = ("actor", "state")


@dataclass(frozen=True)
class RewardSpec:
    """The reward of a run: terms summed with their weights, and the episode modifiers."""

    terms: tuple[str, ...] = ("rnr", "lateral", "fall")
    weights: tuple[float, ...] = ()
    """One weight per term (default: ``DEFAULT_WEIGHTS``)."""
    risd: bool = False
    """Start episodes from a random state of the reference kick (before the ball is touched)."""
    ret: bool = True
    """End an episode when the robot falls or once the ball is gone (moving away, 1 m out)."""

    def __post_init__(self) -> None:
        if not self.terms:
            raise ConfigError(f"a reward needs at least one term; valid: {', '.join(REWARD_TERMS)}")
        for term in self.terms:
            if term not in REWARD_TERMS:
                raise ConfigError(
                    f"reward term {term!r} is not known; valid: {', '.join(REWARD_TERMS + REWARD_MODIFIERS)}"
                )
        if not self.weights:
            object.__setattr__(self, "weights", tuple(DEFAULT_WEIGHTS[t] for t in self.terms))
        object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))
        if len(self.weights) != len(self.terms) or not all(math.isfinite(w) for w in self.weights):
            raise ConfigError(f"reward weights {self.weights!r}: need one finite weight per term {self.terms!r}")

    @classmethod
    def parse(cls, text: str) -> RewardSpec:
        """``rnr+ret``, ``rnr+rrr+risd``, ``rnr:1+lateral:0.5``: terms (optionally ``:weight``) and modifiers."""
        terms, weights, mods = [], [], set()
        for part in (p.strip() for p in text.split("+")):
            name, _, weight = part.partition(":")
            if name in REWARD_MODIFIERS:
                mods.add(name)
                continue
            if name not in REWARD_TERMS:
                raise ConfigError(
                    f"reward {text!r}: {name!r} is not known; valid: {', '.join(REWARD_TERMS + REWARD_MODIFIERS)}"
                )
            terms.append(name)
            try:
                weights.append(float(weight) if weight else DEFAULT_WEIGHTS[name])
            except ValueError:
                raise ConfigError(f"reward {text!r}: weight {weight!r} of {name} is not a number") from None
        return cls(tuple(terms), tuple(weights), risd="risd" in mods, ret="ret" in mods)

    def label(self) -> str:
        parts = [f"{t}:{w:g}" for t, w in zip(self.terms, self.weights, strict=True)]
        return "+".join(parts + [m for m in REWARD_MODIFIERS if getattr(self, m)])


DEFAULT_WEIGHTS: dict[str, float] = {
    "rnr": 1.0,  # metres of ball progress toward the target
    "rrr": 0.02,  # per cycle, in [0, 1]: up to ~2 over a 2 s kick
    "lateral": 0.5,  # per metre of predicted sideways miss
    "height": 1.0,  # per metre of torso drop below standing, per cycle
    "fall": 2.0,  # once, on a fall
    "backswing": 1.0,  # metres of kicking-foot travel backward and up (curriculum)
    "clearance": 1000.0,  # per metre below the swing's clearance, per cycle: 1 mm = 1 m of distance
}


@dataclass(frozen=True)
class PPOConfig:
    """PPO's numbers (cleanrl's ppo_continuous_action names)."""

    learning_rate: float = 3e-4
    value_learning_rate: float = 0.0
    """The critic's learning rate (0: ``learning_rate``); a fine-tuned actor wants small steps,
    a fresh critic large ones."""
    anneal_lr: bool = True
    gamma: float = 0.995
    gae_lambda: float = 0.95
    update_epochs: int = 8
    minibatches: int = 4
    clip_coef: float = 0.2
    clip_vloss: bool = False
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    norm_adv: bool = True
    target_kl: float = 0.0
    """Stop an update's epochs early once the approximate KL exceeds this (0: never)."""
    value_warmup: int = 0
    """Updates at the start that train the critic alone, so the first policy steps see a fitted
    value instead of a random one."""

    def __post_init__(self) -> None:
        _positive(self, ("learning_rate", "clip_coef", "max_grad_norm"))
        for name in ("gamma", "gae_lambda"):
            if not (0.0 <= getattr(self, name) <= 1.0):
                raise ConfigError(f"ppo {name} must be in [0, 1], got {getattr(self, name)!r}")
        for name in ("update_epochs", "minibatches"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ConfigError(f"ppo {name} must be an integer >= 1, got {getattr(self, name)!r}")
        if not (isinstance(self.value_warmup, int) and self.value_warmup >= 0):
            raise ConfigError(f"ppo value_warmup must be an integer >= 0, got {self.value_warmup!r}")
        for name in ("ent_coef", "vf_coef", "target_kl", "value_learning_rate"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ConfigError(f"ppo {name} must be >= 0, got {getattr(self, name)!r}")


@dataclass(frozen=True)
class FinetuneConfig:
    """One fine-tuning run (or baseline). Samples are agent decisions (control cycles the
    policy chose the action of); the hold after the kick is simulated but not counted.

    The field defaults are generic PPO numbers, not a recipe: build a run as ``k2p finetune``
    does, with ``run_defaults(actor).config(...)`` (``HYBRID_DEFAULTS`` from the clone,
    ``SCRATCH_DEFAULTS`` from scratch), which sets the PPO numbers, noise and layout that
    docs/finetune.md measured."""

    obs: str = "phase"
    """``phase``: the time the action aims at (as published); ``ball``: that time and the ball
    relative to the torso; ``state``: that time plus the robot state and the ball (observation.py)."""
    action: str = "reach"
    """How the action's joint targets become velocity commands (commands.py): ``reach`` (the
    clone's law: the hybrid start reproduces the clone exactly), ``pcontrol`` (the keyframe
    player's UT P-control), ``angle_speed`` (target and maximum speed per joint). A PD robot
    (the T1) takes ``reach`` only: the action is the PD target q* (commands.py)."""
    actor: str = "clone"
    """``clone``: PPO on the clone's own weights; ``residual``: the clone frozen plus a learned
    correction (zero at the start); ``scratch``: a fresh 64-64 tanh net; ``curriculum``: scratch
    with the three-phase back-swing curriculum."""
    reward: RewardSpec = field(default_factory=RewardSpec)
    world: WorldConfig = field(default_factory=WorldConfig)
    """The kick world of the robot (worlds.py): the Nao's ``WorldConfig``, or the T1's
    ``T1WorldConfig``."""
    ppo: PPOConfig = field(default_factory=PPOConfig)
    samples: int = 200_000
    workers: int = 2
    envs_per_worker: int = 4
    steps_per_env: int = 128
    """Cycles each env runs per update (envs restart at every update; the last episode is
    bootstrapped with the value)."""
    seed: int = 0
    init_std: float = 0.03
    """Initial standard deviation of the actions [rad] (and of the speed fraction), per cycle."""
    noise: str = "cycle"
    """Exploration (exploration.py): ``cycle``, white noise drawn every cycle; ``episode``, a smooth
    change of the kick over its phase, drawn once per episode (gSDE on phase features)."""
    noise_features: int = 8
    """K, the phase features of ``episode`` noise."""
    critic: str = "actor"
    """What the critic sees: ``actor``, the actor's observation; ``state``, the state observation
    even when the actor sees the phase alone (an asymmetric actor-critic, Pinto et al. 2018: the
    value then knows where the ball lies, which the phase does not tell)."""
    hidden: tuple[int, ...] = (64, 64)
    """Critic, residual and scratch nets: tanh layers."""
    obs_min_std: float = 0.01
    """Floor of the observation normaliser's per-feature standard deviation, in the features' own
    units (s, m, rad, rad/s): every gain at most 100. Without it (0) a feature constant in training
    (the ``ball`` observation's height) is scaled by 10⁴, and the server's robot, standing 0.9 mm
    lower than ours, reaches the policy 4 standard units off (docs/finetune.md). A phase-only run
    normalises bit for bit as with 0 (its one feature, the time, varies by a second). Checkpoints
    written before the floor existed load with 0, as they were trained."""
    hold_s: float = 1.0
    """After the kick ends the robot holds its last target this long (the protocol's fall check)."""
    scratch_duration_s: float = 0.0
    """Kick length of scratch actors (0: the clone's)."""
    checkpoint_every: int = 10
    """Updates between checkpoints."""
    sim: str = "mujoco"
    """Where the envs kick (worlds.SIMULATORS): ``mujoco``, our kick world (the T1's world for the
    T1); ``simspark``, the league's server, one local rcssserver3d per env (the Nao only; the
    server is not bit-deterministic, so a seeded run there does not repeat exactly);
    ``mujoco+simspark``, half of each worker's envs in each (``worlds.env_simulator``)."""
    init_from: str = ""
    """A fine-tuned run (its folder or ``checkpoint.pt``) whose actor, critic and observation
    statistics this run starts from at update 0, with a fresh optimizer and learning-rate anneal:
    a kick trained in our world polished in the server, or under another reward
    (``Runner``; the same clone and model layout). Empty: start from the clone (or from scratch)."""

    def __post_init__(self) -> None:
        for name, valid in (
            ("obs", OBS_KINDS),
            ("action", ACTION_KINDS),
            ("actor", ACTORS),
            ("noise", NOISE_KINDS),
            ("critic", CRITIC_KINDS),
        ):
            if getattr(self, name) not in valid:
                raise ConfigError(f"{name} {getattr(self, name)!r} is not known; valid: {', '.join(valid)}")
        if self.actor == "clone" and self.action == "angle_speed":
            raise ConfigError(
                "actor 'clone' cannot drive action 'angle_speed' (no speed output); use residual or scratch"
            )
        if self.obs != "phase" and self.actor == "clone":
            raise ConfigError(
                f"the clone sees time only: with obs {self.obs!r} use actor residual (clone + correction) or scratch"
            )
        if actuation_kind(self.world.robot_type) == "pd":
            if self.action != "reach":
                raise ConfigError(
                    f"action {self.action!r} is a velocity law; robot {self.world.robot_type!r} takes PD commands: "
                    "valid: reach"
                )
            if self.reward.risd:
                raise ConfigError(
                    f"reward modifier risd is implemented for the Nao's world only, not robot {self.world.robot_type!r}"
                )
        check_simulator(self.sim, self.world.robot_type)
        if "simspark" in self.sim and self.reward.risd:
            raise ConfigError(
                "reward modifier risd restarts from copies of our world's state; the server cannot: drop risd"
            )
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        for name in ("samples", "workers", "envs_per_worker", "steps_per_env", "checkpoint_every", "noise_features"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ConfigError(f"{name} must be an integer >= 1, got {getattr(self, name)!r}")
        if not self.hidden or min(self.hidden) < 1:
            raise ConfigError(f"hidden sizes must be positive, got {self.hidden!r}")
        _positive(self, ("init_std",))
        for name in ("hold_s", "scratch_duration_s", "obs_min_std"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ConfigError(f"{name} must be >= 0, got {getattr(self, name)!r}")

    @property
    def env_obs(self) -> str:
        """The observation kind the envs emit: the actor's, or the state for a state critic (the
        phase vector is the state vector's first element, so the actor reads a prefix)."""
        return "state" if self.critic == "state" else self.obs

    @property
    def n_envs(self) -> int:
        return self.workers * self.envs_per_worker

    @property
    def samples_per_update(self) -> int:
        return self.n_envs * self.steps_per_env

    @property
    def updates(self) -> int:
        return max(1, math.ceil(self.samples / self.samples_per_update))

    def to_json(self) -> str:
        return json.dumps(asdict(self), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> FinetuneConfig:
        data = json.loads(text)
        nested = {"reward": RewardSpec, "ppo": PPOConfig}
        kw = {}
        data.setdefault("obs_min_std", 0.0)  # runs from before the floor were trained without it
        for f in fields(cls):
            if f.name not in data:
                continue
            value = data[f.name]
            if f.name == "world":
                value = world_config_from_dict(value)
            elif f.name in nested:
                value = nested[f.name](**{k: tuple(v) if isinstance(v, list) else v for k, v in value.items()})
            elif isinstance(value, list):
                value = tuple(value)
            kw[f.name] = value
        return cls(**kw)

    def with_(self, **changes) -> FinetuneConfig:
        return replace(self, **changes)


def _positive(obj, names: tuple[str, ...]) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ConfigError(f"{name} must be a positive number, got {value!r}")


@dataclass(frozen=True)
class RunDefaults:
    """What a run takes unless told otherwise, per kind of start (``k2p finetune``'s defaults)."""

    ppo: PPOConfig
    init_std: float
    noise: str
    envs_per_worker: int

    def config(self, **fields) -> FinetuneConfig:
        """A FinetuneConfig with these defaults and ``fields`` set."""
        own = {"ppo": self.ppo, "init_std": self.init_std, "noise": self.noise, "envs_per_worker": self.envs_per_worker}
        return FinetuneConfig(**{**own, **fields})


HYBRID_DEFAULTS = RunDefaults(
    ppo=PPOConfig(
        learning_rate=1e-4, value_learning_rate=1e-3, value_warmup=5, gamma=1.0, gae_lambda=1.0, target_kl=0.0
    ),
    init_std=0.01,
    noise="episode",
    envs_per_worker=8,
)
"""A run from the clone (actor ``clone`` or ``residual``): docs/finetune.md's recipe, the one that
kicked furthest there. Episode noise of 0.01 rad: white noise shakes a kick apart (the clone of
the Nao's default kick falls in 69 % of kicks at 0.01 rad white, 0 % as episode noise; the T1's in
2 of 16 at 0.01 rad white, 16 of 16 at 0.03: ``scripts/noise_sensitivity.py``). Small actor steps
(1e-4), a critic at 1e-3 fitted alone for the first 5 updates, γ = λ = 1 (each cycle credited
with the whole kick's outcome), no KL stop, 8 worlds per worker."""

SCRATCH_DEFAULTS = RunDefaults(ppo=PPOConfig(target_kl=0.02), init_std=0.3, noise="cycle", envs_per_worker=4)
"""A baseline from scratch (``scratch``, ``curriculum``): cleanrl's PPO numbers (PPOConfig's own:
lr 3e-4, γ 0.995, λ 0.95) with a KL stop at 0.02 and white noise of 0.3 rad around the standing pose."""


def run_defaults(actor: str) -> RunDefaults:
    """The defaults of a run with this actor."""
    if actor not in ACTORS:
        raise ConfigError(f"actor {actor!r} is not known; valid: {', '.join(ACTORS)}")
    return SCRATCH_DEFAULTS if actor in ("scratch", "curriculum") else HYBRID_DEFAULTS
