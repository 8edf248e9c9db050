"""How much joint error the server's 0.005 delta threshold forces on any log reader (docs/logs.md).

    .venv/bin/python scripts/log_threshold_floor.py [--robot-type 0] [--step 0.02]

UT's right-leg kick is played in the kick world and written as the server logs it
(`motion/logs/writer.py`: 6 significant digits, a transform resent only once one of its 16
entries moved more than 0.005 from the value last sent). The log is read back with the importer
and every joint value is put in one of three classes: both parts of the joint resent in that
frame, one of them, neither.

The floor: in a frame where no part of joint j's child subtree was resent, changing q_j in that
frame alone by e leaves the log byte for byte the same as long as every part of the subtree stays
within 0.005 (every entry, rotation and position) of the value last sent. The largest such
e+ and e- (by bisection) bound every reader that sees only the log: two motions it cannot tell
apart differ by e+ + e- in q_j, so on one of them it is off by at least (e+ + e-) / 2. (A reader
that assumes smooth motion is not bound by single-frame changes; it is bound by what it assumes.)
"""

from __future__ import annotations

import argparse
import tempfile
import warnings
from pathlib import Path

import mujoco
import numpy as np
from log_roundtrip import ut_kick_rollout  # scripts/ is on the path of a script run from it

from k2p.motion.logs import LogWriteConfig, import_log, write_log
from k2p.motion.logs.bodies import ss_part_order
from k2p.motion.logs.recover import SS_TO_OURS, joint_map
from k2p.motion.robot import mujoco_model, mujoco_qpos_address

THRESHOLD = 0.005


class Parts:
    """Server part transforms of a qpos row, on a reused MjData."""

    def __init__(self, robot_type: int) -> None:
        self.model = mujoco_model(robot_type)
        self.data = mujoco.MjData(self.model)
        self.ids = [self.model.body(b).id for b in ss_part_order(robot_type)]

    def __call__(self, qpos: np.ndarray) -> np.ndarray:
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        out = np.zeros((len(self.ids), 4, 4))
        out[:, 3, 3] = 1.0
        out[:, :3, :3] = self.data.xmat[self.ids].reshape(-1, 3, 3) @ SS_TO_OURS
        out[:, :3, 3] = self.data.xpos[self.ids]
        return out


def subtrees(robot_type: int) -> list[np.ndarray]:
    """Per joint: the parts its child part carries (itself and every descendant)."""
    jm = joint_map(robot_type)
    parent_of = {int(c): int(p) for p, c in zip(jm.parent, jm.child, strict=True)}

    def below(part: int) -> bool:
        while part in parent_of:
            if part == target:
                return True
            part = parent_of[part]
        return part == target

    out = []
    for c in jm.child:
        target = int(c)
        out.append(np.array([p for p in range(len(ss_part_order(robot_type))) if below(p)]))
    return out


def slack(parts: Parts, qpos: np.ndarray, adr: int, sign: float, sent: np.ndarray, sub: np.ndarray) -> float:
    """The largest e (to 1e-6 rad, at most 0.05) with qpos[adr] + sign·e keeping ``sub`` inside the box."""

    def inside(e: float) -> bool:
        q = qpos.copy()
        q[adr] += sign * e
        return bool(np.max(np.abs(parts(q)[sub] - sent[sub])) <= THRESHOLD)

    lo, hi = 0.0, 0.05
    if inside(hi):
        return hi
    while hi - lo > 1e-6:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if inside(mid) else (lo, mid)
    return lo


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot-type", type=int, default=0)
    ap.add_argument("--step", type=float, default=0.02)
    a = ap.parse_args()
    t = a.robot_type
    r = ut_kick_rollout(t)
    every = int(round(a.step / r.dt_s))
    rows = np.arange(0, r.steps, every)
    qpos = np.asarray(r.qpos)[rows, : 7 + len(r.joint_names)]
    truth = np.asarray(r.q_rad)[rows]
    address = mujoco_qpos_address(t)
    qadr = np.array([address[name] for name in r.joint_names])  # q_rad's joint i sits at qpos[qadr[i]]
    assert np.allclose(qpos[:, qadr], truth)
    with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        path = Path(tmp) / "server.log"
        write_log(r, path, LogWriteConfig(step_s=a.step, threshold=THRESHOLD))
        robot = import_log(path).robots[0]
    err = np.abs(robot.q_rad - truth)

    # The writer's resend decisions, replayed: which parts were fresh, and the value last sent.
    parts, jm, subs = Parts(t), joint_map(t), subtrees(t)
    frames = [parts(q) for q in qpos]
    sent = frames[0].copy()
    fresh = np.ones((len(rows), len(sent)), dtype=bool)
    last_full = 0.0
    floor = np.zeros_like(err)
    for k in range(1, len(rows)):
        time_s = float(r.time_s[rows[k]])
        if time_s - last_full > 3.0:
            last_full, sent = time_s, frames[k].copy()
            continue
        moved = np.max(np.abs(frames[k] - sent), axis=(1, 2)) > THRESHOLD
        fresh[k] = moved
        sent[moved] = frames[k][moved]
        for j, sub in enumerate(subs):
            if not fresh[k, sub].any():
                e = slack(parts, qpos[k], qadr[j], +1, sent, sub) + slack(parts, qpos[k], qadr[j], -1, sent, sub)
                floor[k, j] = e / 2
    n_fresh = fresh[:, jm.parent].astype(int) + fresh[:, jm.child]
    print(f"type {t}, {len(rows)} frames at {a.step} s, {err.size} joint values; importer error [rad]:")
    print("| parts resent | share | max | mean | > 1e-3 |")
    print("|---|---|---|---|---|")
    for n, label in ((2, "both"), (1, "one"), (0, "neither")):
        e = err[n_fresh == n]
        share, over = 100 * e.size / err.size, 100 * (e > 1e-3).mean()
        print(f"| {label} | {share:.0f} % | {e.max():.2e} | {e.mean():.2e} | {over:.1f} % |")
    k, j = np.unravel_index(np.argmax(err), err.shape)
    print(
        f"largest error {err[k, j]:.4f} rad: {jm.names[j]}, frame {k}, parts resent {n_fresh[k, j]}; "
        f"worst two-frame speed of that joint {np.abs(np.diff(truth[:, j])).max() / a.step:.2f} rad/s"
    )
    hidden = floor > 0
    kf, jf = np.unravel_index(np.argmax(floor), floor.shape)
    print(
        f"floor: {100 * hidden.mean():.0f} % of the values have no resent part below the joint; "
        f"a log-only reader is off by >= {floor.max():.4f} rad on one of two motions that give the same log "
        f"({jm.names[jf]}, frame {kf}); floor > 1e-3 rad for {100 * (floor > 1e-3).mean():.0f} % of all values, "
        f"median floor where hidden {np.median(floor[hidden]):.4f} rad"
    )


if __name__ == "__main__":
    main()
