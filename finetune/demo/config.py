"""DemoConfig: every number of a ``k2p demo`` run, frozen and validated once.

The fine-tuning settings live here and nowhere else: ``FINETUNE`` is the run of
docs/finetune.md that kicked furthest there and stood in the server, ``k2p finetune clone.pt
--obs ball --reward rnr+lateral+fall+clearance+ret --samples 1000000``: the clone frozen plus a
correction that sees the time and where the ball lay when the kick began (actor residual,
observation ball, the critic seeing the same), reach law, ``rnr+lateral+fall+clearance+ret``,
episode noise of std 0.01 rad, learning rate 1e-4 and the critic's 1e-3 after 5 updates of the
critic alone, γ = λ = 1, no KL stop, 8 worlds per worker, with two of the clone's kicks per env
and update (``kicks_per_update``, as ``k2p finetune`` takes them), so that every update ends
episodes and the learning curve has a kick distance. ``FULL`` and ``QUICK`` differ only in their
budgets.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from k2p.imitation.train import TrainConfig
from k2p.motion.errors import ConfigError

from ..config import HYBRID_DEFAULTS, FinetuneConfig, RewardSpec
from ..reference import KICKS_PER_UPDATE

DEFAULT_KICK: Path = Path(__file__).resolve().parents[2] / "keyframes" / "k2p_kick_right.kf.toml"
"""Our default kick, shipped in the repository's ``keyframes/``."""

DEMO_REWARD = RewardSpec(("rnr", "lateral", "fall", "clearance"))
"""``rnr+lateral+fall+clearance+ret``: ``k2p finetune``'s default and the kicking toe's clearance,
so that the kick stands in the league's server too (docs/finetune.md, "Why a long-trained kick
falls in the server": without it the same run falls in 28 % of its server kicks)."""
FINETUNE = HYBRID_DEFAULTS.config(
    obs="ball", actor="residual", reward=DEMO_REWARD, samples=1_000_000, workers=2, checkpoint_every=5
)
"""The fine-tuning run of the full demo: ``k2p finetune clone.pt --obs ball --reward
rnr+lateral+fall+clearance+ret --samples 1000000`` (``k2p finetune``'s defaults for a run from the
clone, the ball observation, the toe's clearance); its ``steps_per_env`` is set from the clone
(``DemoConfig.kicks_per_update``)."""


@dataclass(frozen=True)
class DemoConfig:
    """One demo: the kick, the seed (clone weights, PPO, trial ball offsets), the budgets of
    each stage, and the evaluation (``trials`` kicks per source in the kick world, the same
    seeds for every source; ``simspark_trials`` in the league's server when one is found)."""

    kick: Path = DEFAULT_KICK
    seed: int = 0
    clone: TrainConfig = field(default_factory=TrainConfig)
    finetune: FinetuneConfig = FINETUNE
    kicks_per_update: int = KICKS_PER_UPDATE
    """Fine-tuning cycles per env and update: this many of the clone's kicks (0: the
    ``finetune`` config's ``steps_per_env`` as it is)."""
    trials: int = 100
    simspark_trials: int = 100
    simspark_workers: int = 2
    """Local servers the SimSpark evaluation runs (one robot each)."""
    eval_workers: int = 2
    """Threads of the kick-world evaluation (the numbers do not depend on them)."""
    dataset_hold_s: float = 0.1
    """The final pose held after the kick in the dataset (``k2p dataset --hold``)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "kick", Path(self.kick))
        if not (isinstance(self.kicks_per_update, int) and self.kicks_per_update >= 0):
            raise ConfigError(f"demo kicks_per_update must be an integer >= 0, got {self.kicks_per_update!r}")
        for name in ("trials", "simspark_trials", "simspark_workers", "eval_workers"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 1):
                raise ConfigError(f"demo {name} must be an integer >= 1, got {value!r}")
        if not self.dataset_hold_s >= 0:
            raise ConfigError(f"demo dataset_hold_s must be >= 0, got {self.dataset_hold_s!r}")

    def with_seed(self, seed: int) -> DemoConfig:
        """The same demo under another seed (clone, fine-tuning and trial seeds alike)."""
        return replace(self, seed=seed, clone=replace(self.clone, seed=seed), finetune=self.finetune.with_(seed=seed))

    def to_dict(self) -> dict:
        out = asdict(self)
        out["kick"] = str(self.kick)
        out["finetune"] = json.loads(self.finetune.to_json())
        return out


FULL = DemoConfig()
"""``k2p demo``: the budgets of the full demo (its measured wall time: docs/demo.md)."""

QUICK = replace(
    FULL,
    finetune=FINETUNE.with_(samples=25_088, envs_per_worker=4, checkpoint_every=2),
    trials=50,
    simspark_trials=4,
)
"""``k2p demo --quick``: the same stages with a small fine-tuning budget (8 updates of 4 worlds per
worker, the first 5 the critic's alone), 50 kicks per source in the kick world (the first 50 of
the full demo's ball spots; the 100-kick evaluations were half of the quick demo's time) and 4
SimSpark kicks per source."""


def demo_config(quick: bool = False, seed: int = 0) -> DemoConfig:
    return (QUICK if quick else FULL).with_seed(seed)
