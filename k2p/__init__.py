"""k2p: keyframe-to-policy. The command line lives in ``k2p.cli``; the libraries are
``k2p.motion`` (robot, formats, world, evaluation), ``k2p.imitation`` (cloning) and
``k2p.finetune`` (PPO and search)."""

__version__ = "0.1.0"
