"""``k2p finetune CLONE.pt -o RUN``: PPO from the cloned kick (the hybrid model), or a baseline
from scratch (``--scratch``), in the kick world."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ._options import add_robot_option, check_robot_agrees


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from k2p.finetune.worlds import SIMULATORS

    parser.add_argument(
        "clone", type=Path, help="clone checkpoint (.pt, from `k2p clone`): the start and the reference kick"
    )
    parser.add_argument(
        "-o", "--output", type=Path, required=True, help="run folder (checkpoint.pt, tb/, learning_curve.png)"
    )
    add_robot_option(parser, derived="the clone's")
    parser.add_argument(
        "--reward",
        default="rnr+lateral+fall+ret",
        help="reward terms and modifiers joined by +, a term may carry :weight (terms: rnr rrr lateral "
        "height fall backswing clearance; modifiers: risd ret; default rnr+lateral+fall+ret)",
    )
    parser.add_argument(
        "--obs",
        choices=("phase", "ball", "state"),
        default="phase",
        help="observation: the kick's time (phase, as published), that and the ball (ball), or the robot state too "
        "(state); ball and state train a correction of the frozen clone (default phase)",
    )
    parser.add_argument(
        "--action",
        choices=("reach", "pcontrol", "angle_speed"),
        default="reach",
        help="how targets become commands (default reach, the clone's law)",
    )
    parser.add_argument("--residual", action="store_true", help="keep the clone frozen and learn a correction")
    parser.add_argument(
        "--scratch",
        choices=("mlp", "curriculum"),
        nargs="?",
        const="mlp",
        default=None,
        help="baseline from scratch: a 64-64 tanh net (mlp) or the three-phase curriculum kick",
    )
    parser.add_argument(
        "--sim",
        choices=SIMULATORS,
        default="mujoco",
        help="where the kicks train (default mujoco: k2p's kick world; simspark: the league's server "
        "rcssserver3d, one local server per env, the Nao only; mujoco+simspark: half the envs in each)",
    )
    parser.add_argument("--samples", type=int, default=200_000, help="agent samples to train on (default 200000)")
    parser.add_argument("--workers", type=int, default=2, help="sampling processes (default 2)")
    parser.add_argument(
        "--envs-per-worker",
        type=int,
        default=None,
        help="kick worlds per worker (default: from the clone 8, scratch 4)",
    )
    parser.add_argument(
        "--steps-per-env",
        type=int,
        default=None,
        help="cycles per env and update (default: two of the clone's kicks, so every update ends episodes)",
    )
    parser.add_argument("--ball-offset", type=float, default=None, help="training ball offset ± m (default 0.02)")
    parser.add_argument(
        "--lr",
        type=float,
        default=None,
        help="the actor's Adam learning rate (default: from the clone 1e-4, scratch 3e-4)",
    )
    parser.add_argument(
        "--value-lr",
        type=float,
        default=None,
        help="the critic's Adam learning rate (default: from the clone 1e-3, scratch the same as --lr; 0: --lr)",
    )
    parser.add_argument(
        "--init-std",
        type=float,
        default=None,
        help="initial action std [rad] (default: from the clone 0.01, scratch 0.3)",
    )
    parser.add_argument(
        "--target-kl",
        type=float,
        default=None,
        help="stop an update's epochs once the approximate KL exceeds this (0: never; default: from the clone 0, "
        "scratch 0.02)",
    )
    parser.add_argument(
        "--noise",
        choices=("cycle", "episode"),
        default=None,
        help="exploration: white noise every cycle, or a smooth change of the kick drawn once per episode "
        "(default: from the clone episode, scratch cycle)",
    )
    parser.add_argument("--noise-features", type=int, default=8, help="phase features of episode noise (default 8)")
    parser.add_argument(
        "--obs-min-std",
        type=float,
        default=None,
        help="floor of the observation normaliser's standard deviation per feature, in its own units (default "
        "0.01; 0: none, as the runs before it, and a feature that never varies in training, the ball's height, is "
        "scaled by 1e4)",
    )
    parser.add_argument(
        "--critic",
        choices=("actor", "state"),
        default="actor",
        help="what the critic sees: the actor's observation, or the state (with the ball) even for a "
        "phase actor (default actor)",
    )
    parser.add_argument(
        "--value-warmup",
        type=int,
        default=None,
        help="first updates that train the critic alone (default: from the clone 5, scratch 0)",
    )
    parser.add_argument("--gamma", type=float, default=None, help="discount (default: from the clone 1, scratch 0.995)")
    parser.add_argument(
        "--gae-lambda", type=float, default=None, help="GAE lambda (default: from the clone 1, scratch 0.95)"
    )
    parser.add_argument("--epochs", type=int, default=8, help="PPO epochs per update (default 8)")
    parser.add_argument(
        "--init",
        type=Path,
        default=None,
        metavar="RUN",
        help="start from this fine-tuned run's weights (its folder or checkpoint.pt; the same clone and --obs, "
        "--residual, --action, --critic, --noise): e.g. polish a kick trained here in the server (--sim simspark)",
    )
    parser.add_argument("--checkpoint-every", type=int, default=10, help="updates between checkpoints (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    parser.add_argument("--resume", action="store_true", help="go on from RUN/checkpoint.pt")
    parser.add_argument("--json", action="store_true", help="print the final figures as JSON")


def build_config(args: argparse.Namespace, robot_type):
    """The run's config: the defaults of its kind of start (``run_defaults``), changed by every
    option given."""
    from dataclasses import replace

    from k2p.finetune.config import RewardSpec, run_defaults
    from k2p.finetune.worlds import world_config

    world = {}
    if args.ball_offset is not None:
        world["ball_offset_range_m"] = args.ball_offset
    actor = "residual" if args.residual or (args.obs != "phase" and not args.scratch) else "clone"
    if args.scratch:
        actor = "scratch" if args.scratch == "mlp" else "curriculum"
    defaults = run_defaults(actor)
    ppo = {
        "learning_rate": args.lr,
        "value_learning_rate": args.value_lr,
        "target_kl": args.target_kl,
        "value_warmup": args.value_warmup,
        "gamma": args.gamma,
        "gae_lambda": args.gae_lambda,
    }
    given = {
        "init_std": args.init_std,
        "noise": args.noise,
        "envs_per_worker": args.envs_per_worker,
        "obs_min_std": args.obs_min_std,
    }
    return defaults.config(
        obs=args.obs,
        action=args.action,
        actor=actor,
        reward=RewardSpec.parse(args.reward),
        world=world_config(robot_type, **world),
        ppo=replace(defaults.ppo, update_epochs=args.epochs, **{k: v for k, v in ppo.items() if v is not None}),
        samples=args.samples,
        workers=args.workers,
        steps_per_env=args.steps_per_env,
        seed=args.seed,
        noise_features=args.noise_features,
        critic=args.critic,
        checkpoint_every=args.checkpoint_every,
        sim=args.sim,
        init_from="" if args.init is None else str(args.init.resolve()),
        **{k: v for k, v in given.items() if v is not None},
    )


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from k2p.finetune.distributed import Distributed
    from k2p.finetune.runner import Runner
    from k2p.imitation.checkpoint import load_checkpoint

    clone = load_checkpoint(args.clone)
    check_robot_agrees(args.robot, clone.config.robot_type, f"{args.clone} is a clone")
    if args.steps_per_env is None:
        from k2p.finetune.reference import clone_reference, default_steps_per_env

        args.steps_per_env = default_steps_per_env(clone_reference(clone.net))
    config = build_config(args, clone.config.robot_type)
    if args.resume and args.obs_min_std is None and (args.output / "checkpoint.pt").is_file():
        from k2p.finetune.checkpoint import load_checkpoint as load_run

        # a run goes on with the normaliser it was trained with (0 for runs from before the floor)
        config = config.with_(obs_min_std=load_run(args.output / "checkpoint.pt").config.obs_min_std)
    elif args.init is not None and args.obs_min_std is None:
        from k2p.finetune.checkpoint import load_checkpoint as load_run
        from k2p.finetune.runner import run_checkpoint

        # the normaliser the run it starts from was trained with
        config = config.with_(obs_min_std=load_run(run_checkpoint(args.init)).config.obs_min_std)
    if "simspark" in config.sim:  # before any worker starts: a missing server is one line
        from k2p.motion.simspark import find_server

        find_server()
        if "clearance" in config.reward.terms:
            print(
                "k2p finetune: warning: clearance's 10 mm margin is the gap between the server's toe and ours; "
                "with --sim simspark it reads the server's own toe, where a polish with it kicked less far "
                "(docs/finetune.md, the rewards table)",
                file=sys.stderr,
            )
    dist = None
    if Distributed.requested():  # under torchrun
        if config.ppo.target_kl > 0:
            from k2p.motion.errors import ConfigError

            raise ConfigError("--target-kl must be 0 under torchrun (the ranks would stop their epochs apart)")
        dist = Distributed()
    runner = Runner(config, clone.net, args.output, resume=args.resume, distributed=dist)
    done = runner.ckpt.samples
    ranks = 1 if dist is None else dist.world_size
    with tqdm(
        total=config.updates * config.samples_per_update * ranks,
        initial=done,
        desc="finetune",
        unit="sample",
        file=sys.stderr,
        disable=None if runner.is_main else True,
        unit_scale=True,
    ) as bar:

        def progress(figures: dict) -> None:
            bar.update(figures["samples"])
            bar.set_postfix(
                sps=f"{figures['perf/samples_per_s']:.0f}", dist_m=f"{figures.get('kick/distance_m', float('nan')):.2f}"
            )

        try:
            ckpt = runner.train(progress)
        finally:
            if dist is not None:
                dist.close()
    if not runner.is_main:
        return 0
    last = ckpt.history[-1] if ckpt.history else {}
    summary = {
        "run": str(args.output),
        "checkpoint": str(args.output / "checkpoint.pt"),
        "updates": ckpt.update,
        "samples": ckpt.samples,
        "reward": config.reward.label(),
        "actor": config.actor,
        "obs": config.obs,
        "seed": config.seed,
        "sim": config.sim,
        "wall_s": sum(h["samples"] / h["perf/samples_per_s"] for h in ckpt.history),
        **{k: last[k] for k in ("kick/distance_m", "kick/fall_rate", "perf/samples_per_s") if k in last},
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"{summary['checkpoint']}: {summary['samples']:,} samples in {summary['updates']} updates "
            f"({summary['wall_s']:.0f} s), last update: predicted distance "
            f"{last.get('kick/distance_m', float('nan')):.2f} m, "
            f"falls {100 * last.get('kick/fall_rate', 0):.0f} %, {last.get('perf/samples_per_s', 0):.0f} samples/s; "
            f"actor {config.actor}, obs {config.obs}, reward {config.reward.label()}, seed {config.seed}"
        )
    return 0
