"""The server's state at its ball contact, put into the kick world: does our contact rule give the
server's ball?

One kick (no ball offset) runs in the server. At the cycle the server finds the ball contact, the
kick world takes the server's torso pose, joint angles (which already carry the server's lead),
their cycle-to-cycle velocities and the ball, and applies our ball contact once: with the bodies
where those joints put them, and with them moved by the drift that ``ServerPose`` accumulates over
the server's own joint history (docs/fidelity.md). Printed: the contacts found and the ball's
velocity after each, against the server's.

    K2P_SIMSPARK_PREFIX=~/.cache/k2p/simspark-0.7.3 \\
        .venv/bin/python scripts/server_contact_replay.py "UT t0"
    .venv/bin/python scripts/server_contact_replay.py keyframes/k2p_kick_right.kf.toml
"""

from __future__ import annotations

import argparse

import numpy as np

from k2p.motion.evaluate import Protocol, run_trial
from k2p.motion.fidelity.kicks import DEFAULT_EXTERNAL, SHARED_KICKS
from k2p.motion.formats import load_motion
from k2p.motion.player import KeyframePlayer
from k2p.motion.simspark.world import SimSparkWorld
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("kick", help="a shared kick's label (k2p fidelity --kicks) or a keyframe file")
    args = p.parse_args()
    shared = {k.label: k for k in SHARED_KICKS}
    if args.kick in shared:
        make_policy, robot_type = shared[args.kick].make_policy(DEFAULT_EXTERNAL), shared[args.kick].robot_type
    else:
        motion = load_motion(args.kick)
        make_policy, robot_type = (lambda: KeyframePlayer(motion)), motion.robot_type
    config = WorldConfig(robot_type=robot_type)
    server = SimSparkWorld(config)
    seen = {}

    def record(obs, _action) -> None:
        seen[obs.step] = obs

    try:
        run_trial(server, make_policy(), (0.0, 0.0), Protocol(), on_cycle=record)
    finally:
        server.close()
    steps = sorted(seen)
    start = seen[steps[0]].ball_pos_world
    moved = next(n for n in steps if np.linalg.norm(seen[n].ball_pos_world - start) > 0.002)
    contact = moved - 1  # the server found the contact in the state at the start of this cycle's step

    world = KickWorld(config)
    m, d = world.model, world.data
    pose = world.ball_contact.pose  # type: ignore[union-attr]

    for a, b in zip(steps, steps[1:], strict=False):  # the drift over the server's own history
        if b > contact:
            break
        world.put_observed(seen[b], seen[a], seen[b])  # the state after the step a -> b, with its velocities
        pose.advance_drift(d)
    offsets = pose.offsets_m(d).copy()
    foot = m.body("rfoot").id
    np.set_printoptions(precision=2, suppress=True)
    print(
        f"{args.kick}: the server finds the ball contact at cycle {contact}; its kicking foot sits "
        f"{offsets[foot] * 100} cm off its joints (the drift)"
    )
    for label, off in (("on the joints", None), ("with the drift", offsets)):
        world.put_observed(seen[contact], seen[contact], seen[contact + 1])  # the step that solves the contact
        contacts = world.ball_contact._solve(d, off)  # type: ignore[union-attr]
        found = [(m.geom(c.geom).name, c.normal_world.round(2)) for c in contacts]
        print(f"  ours, bodies {label}: contacts {found}, ball {d.qvel[world._bv : world._bv + 3]} m/s")
    exit_v = (seen[moved].ball_pos_world - seen[contact].ball_pos_world) / pose.dt_s
    print(f"  the server: ball {exit_v} m/s")


if __name__ == "__main__":
    main()
