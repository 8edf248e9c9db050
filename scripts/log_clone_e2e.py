"""End to end through a monitor log: another team's kick -> rollout -> SimSpark log -> import ->
clone -> eval, beside the original kick under the same protocol (docs/logs.md).

    .venv/bin/python scripts/log_clone_e2e.py --robot-type 0 --trials 100 --out runs/log_e2e
    .venv/bin/python scripts/log_clone_e2e.py --in-server --trials 100 --out runs/log_e2e_server
    .venv/bin/python scripts/log_clone_e2e.py --source ../shared/external-keyframes/fcportugal/slot/r4/Kick_Motion.xml \
        --robot-type 4 --out runs/log_e2e_fcp_r4

Without --source: UT's kick.skl with defaultParams.txt + defaultParams_t<T>.txt, SKILL_KICK_RIGHT_LEG.
With --in-server the kick plays in the league's server (rcssserver3d, ``motion/simspark/recording.py``)
while the server's own MonitorLogger records it, as in a match, and the three are evaluated there
(``--sim simspark``); without it, our world's rollout is written as a server log (``k2p export
--to simspark-log``'s writer) and evaluated in our world.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

from k2p.motion.episode import run_episode
from k2p.motion.fidelity.kicks import DEFAULT_EXTERNAL
from k2p.motion.logs import LogWriteConfig, write_log
from k2p.motion.simspark.recording import record_kick
from k2p.motion.sources import SourceOptions, load_source
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld

UT = DEFAULT_EXTERNAL / "utaustinvilla"


def k2p(*args: str) -> dict:
    out = subprocess.run([sys.executable, "-m", "k2p.cli", *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot-type", type=int, default=0)
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--log-step", type=float, default=0.02)
    ap.add_argument("--rollout-s", type=float, default=5.0)
    ap.add_argument("--out", type=Path, default=Path("runs/log_e2e"))
    ap.add_argument("--source", type=Path, help="another team's keyframe file (default: UT's kick.skl)")
    ap.add_argument("--in-server", action="store_true", help="play, log and evaluate in rcssserver3d")
    a = ap.parse_args()
    t, out = a.robot_type, a.out
    out.mkdir(parents=True, exist_ok=True)
    if a.source is None:
        kick = UT / "skills" / "kick.skl"
        params = [str(UT / "paramfiles" / "defaultParams.txt"), str(UT / "paramfiles" / f"defaultParams_t{t}.txt")]
        options, skill = SourceOptions(robot_type=t, params=tuple(params), skill="SKILL_KICK_RIGHT_LEG"), True
    else:
        kick, params, options, skill = a.source, [], SourceOptions(robot_type=t), False
    make = load_source(kick, options).make_policy
    log = out / f"original_t{t}.log"
    if a.in_server:
        record_kick(make(), log, cycles=round(a.rollout_s / 0.02), robot_type=t, log_step_s=a.log_step)
    else:
        rollout = run_episode(KickWorld(WorldConfig(robot_type=t)), make(), max_time_s=a.rollout_s, source=str(kick))
        write_log(rollout, log, LogWriteConfig(step_s=a.log_step))
        rollout.save(out / "original.rollout.npz")
    imported = k2p("log-import", str(log), "--kicks-only", "-o", str(out / "import"))
    kick0 = imported["kicks"][0]
    kf, ds = kick0["files"]
    clone = k2p("clone", ds, "-o", str(out / "clone.pt"))
    common = ["--trials", str(a.trials), "--workers", "2", *(["--sim", "simspark"] if a.in_server else [])]
    read = [*(["--params", *params, "--skill", "SKILL_KICK_RIGHT_LEG"] if skill else []), "--robot-type", str(t)]
    rows = {
        f"original ({kick.name})": k2p("eval", str(kick), *read, *common),
        "imported keyframes": k2p("eval", kf, *common),
        "clone of the import": k2p("eval", str(out / "clone.pt"), *common),
    }
    base = rows[f"original ({kick.name})"]
    print(json.dumps({"kick": kick0, "clone": {k: clone[k] for k in ("epochs", "mae_rad", "max_error_rad")}}, indent=1))
    print("| source | accuracy | distance [m] | % of original |")
    print("|---|---|---|---|")
    for name, r in rows.items():
        d, d0 = r["distance_mean_m"], base["distance_mean_m"]
        print(
            f"| {name} | {100 * r['accuracy']:.0f} % | {d:.2f} ± {r['distance_std_m']:.2f} | {100 * d / d0:.1f} % |"
            f" falls {100 * r['fall_rate']:.0f} %"
        )
    (out / "e2e.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
