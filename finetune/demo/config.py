"""DemoConfig: every number of a ``k2p demo`` run, frozen and validated once.

The demo starts from our default kick searched in the league's server (``SEARCHED_KICK``, made
by ``k2p tune`` from ``DEFAULT_KICK``: the command is in its header), and shows the default kick
beside it as the row every distance is compared with (``baseline``).

The fine-tuning settings live here and nowhere else: ``FINETUNE`` is the run of
docs/finetune.md, "From a searched keyframe", that met the goals there, ``k2p finetune clone.pt
--obs ball --reward rnr+lateral:2+fall+clearance+ret --samples 1000000``: the clone frozen plus a
correction that sees the time and where the ball lay when the kick began (actor residual,
observation ball, the critic seeing the same), reach law, ``rnr+lateral:2+fall+clearance+ret``,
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

KEYFRAMES: Path = Path(__file__).resolve().parents[2] / "keyframes"
DEFAULT_KICK: Path = KEYFRAMES / "k2p_kick_right.kf.toml"
"""Our default kick, shipped in the repository's ``keyframes/``."""
SEARCHED_KICK: Path = KEYFRAMES / "k2p_kick_right_searched.kf.toml"
"""The default kick searched in the league's server (``k2p tune … --sim simspark``: its fold,
wait and swing; docs/search.md), shipped beside it: the demo clones and fine-tunes this one."""

DEMO_REWARD = RewardSpec.parse("rnr+lateral:2+fall+clearance+ret")
"""``rnr+lateral:2+fall+clearance+ret``: ``k2p finetune``'s default terms with the lateral term
doubled (with the default 0.5 the searched kick's run misses sideways by 0.36 m on average; with 2,
0.11 m: docs/finetune.md, "From a searched keyframe"), and the kicking toe's clearance, so that
the kick stands in the league's server too (docs/finetune.md, "Why a long-trained kick falls in
the server")."""
FINETUNE = HYBRID_DEFAULTS.config(
    obs="ball", actor="residual", reward=DEMO_REWARD, samples=1_000_000, workers=2, checkpoint_every=5
)
"""The fine-tuning run of the full demo: ``k2p finetune clone.pt --obs ball --reward
rnr+lateral:2+fall+clearance+ret --samples 1000000`` (``k2p finetune``'s defaults for a run from
the clone, the ball observation, the doubled lateral term, the toe's clearance); its
``steps_per_env`` is set from the clone (``DemoConfig.kicks_per_update``)."""

POLISH_REWARD = RewardSpec.parse("rnr+lateral:2+fall+ret")
"""The polish's reward: the demo's without ``clearance``, whose 10 mm margin covers the gap between
our toe and the server's, where the server's own kicks now judge the toe (``k2p finetune`` warns
of it with the server)."""
POLISH: tuple[FinetuneConfig, ...] = (
    FINETUNE.with_(sim="mujoco+simspark", reward=POLISH_REWARD, samples=250_000, checkpoint_every=4),
)
"""When a server is found, the fine-tuned kick is polished in both worlds at once: 250 k samples,
half of each worker's envs in the league's server and half in ours (``k2p finetune clone.pt
--init RUN --sim mujoco+simspark --obs ball --reward rnr+lateral:2+fall+ret --samples 250000``).
Trained here alone the kick goes 6.30 m here and 5.73 m in the server; polished in the server
alone, 6.12 m there and 5.83 m here, where our toe only grazes the balls the server's reaches;
polished in both, 6.33 m here and 6.06 m there (docs/finetune.md, "In both worlds at once")."""


@dataclass(frozen=True)
class DemoConfig:
    """One demo: the kick, the seed (clone weights, PPO, trial ball offsets), the budgets of
    each stage, and the evaluation (``trials`` kicks per source in the kick world, the same
    seeds for every source; ``simspark_trials`` in the league's server when one is found)."""

    kick: Path = SEARCHED_KICK
    """The keyframes that become the dataset, the clone and the fine-tuned kick."""
    baseline: Path | None = DEFAULT_KICK
    """The keyframes ``kick`` was searched from (``k2p tune``): evaluated beside it, as the row
    every distance is compared with. None, or the kick itself: the kick is that row."""
    seed: int = 0
    clone: TrainConfig = field(default_factory=TrainConfig)
    finetune: FinetuneConfig = FINETUNE
    polish: tuple[FinetuneConfig, ...] = POLISH
    """Runs after ``finetune`` when a SimSpark server is found, each from the weights of the one
    before (``init_from``, set by the demo); without a server the fine-tuned kick is ``finetune``'s."""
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
        if self.baseline is not None:
            object.__setattr__(self, "baseline", Path(self.baseline))
        if not (isinstance(self.kicks_per_update, int) and self.kicks_per_update >= 0):
            raise ConfigError(f"demo kicks_per_update must be an integer >= 0, got {self.kicks_per_update!r}")
        for name in ("trials", "simspark_trials", "simspark_workers", "eval_workers"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 1):
                raise ConfigError(f"demo {name} must be an integer >= 1, got {value!r}")
        if not self.dataset_hold_s >= 0:
            raise ConfigError(f"demo dataset_hold_s must be >= 0, got {self.dataset_hold_s!r}")

    def searched_from(self) -> Path | None:
        """The baseline keyframes when they are another file than the kick's (else None)."""
        if self.baseline is None or self.baseline.resolve() == self.kick.resolve():
            return None
        return self.baseline

    def with_seed(self, seed: int) -> DemoConfig:
        """The same demo under another seed (clone, fine-tuning and trial seeds alike)."""
        return replace(
            self,
            seed=seed,
            clone=replace(self.clone, seed=seed),
            finetune=self.finetune.with_(seed=seed),
            polish=tuple(p.with_(seed=seed) for p in self.polish),
        )

    def to_dict(self) -> dict:
        out = asdict(self)
        out["kick"] = str(self.kick)
        out["baseline"] = None if self.baseline is None else str(self.baseline)
        out["finetune"] = json.loads(self.finetune.to_json())
        out["polish"] = [json.loads(p.to_json()) for p in self.polish]
        return out


FULL = DemoConfig()
"""``k2p demo``: the budgets of the full demo (its measured wall time: docs/demo.md)."""

QUICK = replace(
    FULL,
    finetune=FINETUNE.with_(samples=25_088, envs_per_worker=4, checkpoint_every=2),
    polish=tuple(p.with_(samples=3_136, envs_per_worker=4, checkpoint_every=2) for p in POLISH),
    trials=50,
    simspark_trials=4,
)
"""``k2p demo --quick``: the same stages with a small fine-tuning budget (8 updates of 4 worlds per
worker, the first 5 the critic's alone; one update of each polish), 50 kicks per source in the
kick world (the first 50 of the full demo's ball spots; the 100-kick evaluations were half of the
quick demo's time) and 4 SimSpark kicks per source."""


def demo_config(quick: bool = False, seed: int = 0) -> DemoConfig:
    return (QUICK if quick else FULL).with_seed(seed)
