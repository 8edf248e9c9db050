"""The SimSpark client without a server: wire format, perceptors, effectors, the scene graph,
the server scripts, and every failure path (no server, garbage, a closed connection, a
timeout) as a one-line ServerError. A fake server on loopback stands in for rcssserver3d."""

from __future__ import annotations

import math
import socket
import struct
import threading

import numpy as np
import pytest

from k2p.cli import main
from k2p.motion.errors import ServerError
from k2p.motion.joints import JOINTS_22, JOINTS_24
from k2p.motion.simspark import SceneGraph, ServerAddress, parse_percept
from k2p.motion.simspark.effectors import effector_name, joint_velocity_message
from k2p.motion.simspark.frames import body_rotation_ours, quat_wxyz
from k2p.motion.simspark.perceptors import ss_to_ours
from k2p.motion.simspark.scene import PART_NAMES_22
from k2p.motion.simspark.server import ServerInstall, find_server, write_scripts
from k2p.motion.simspark.wire import MessageSocket, frame, parse_sexp


def _percept_text(angles_deg: dict[str, float], gyro=(10.0, 20.0, 30.0), extra: str = "") -> str:
    hj = "".join(f"(HJ (n {n}) (ax {a:.2f}))" for n, a in angles_deg.items())
    return (
        f"(time (now 12.34))(GS (unum 1) (team left) (t 1.22) (pm PlayOn))"
        f"(GYR (n torso) (rt {gyro[0]} {gyro[1]} {gyro[2]}))(ACC (n torso) (a 0.1 0.2 9.81)){hj}"
        f"(FRP (n rf) (c 0.01 0.02 -0.01) (f 1 2 30)){extra}(See (B (pol 1 2 3)))"
    )


# ---- wire --------------------------------------------------------------------------------------


def test_sexp_round_trip_and_errors():
    assert parse_sexp("(a (b 1) c)(d)") == [["a", ["b", "1"], "c"], ["d"]]
    assert parse_sexp("(nd(nd))") == [["nd", ["nd"]]]
    with pytest.raises(ServerError, match="unclosed"):
        parse_sexp("(a (b 1)")
    with pytest.raises(ServerError, match=r"unbalanced '\)'"):
        parse_sexp("(a))")


def test_frame_is_big_endian_length_prefix():
    assert frame("(syn)") == struct.pack(">I", 5) + b"(syn)"


# ---- perceptors and effectors ------------------------------------------------------------------


def test_percept_angles_radians_in_canonical_order_and_frames():
    angles = {n: 10.0 + i for i, n in enumerate(reversed(JOINTS_22))}  # the server's order is not ours
    p = parse_percept(_percept_text(angles), JOINTS_22)
    assert p.time_s == pytest.approx(12.34) and p.game_time_s == pytest.approx(1.22) and p.play_mode == "PlayOn"
    np.testing.assert_allclose(p.q_rad, [math.radians(angles[n]) for n in JOINTS_22])
    # GYR (X right, Y forward, Z up; deg/s) -> ours (x forward, y left, z up; rad/s)
    np.testing.assert_allclose(p.gyro_rad_s, np.radians([20.0, -10.0, 30.0]))
    np.testing.assert_allclose(p.acc_m_s2, [0.2, -0.1, 9.81])
    np.testing.assert_allclose(p.foot_forces["rf"].force_n, [2.0, -1.0, 30.0])


def test_percept_missing_joint_is_one_line_error():
    angles = {n: 0.0 for n in JOINTS_22}
    with pytest.raises(ServerError, match="HJ llj7") as info:
        parse_percept(_percept_text(angles), JOINTS_24)
    assert "\n" not in str(info.value)
    with pytest.raises(ServerError, match="expected a number"):
        parse_percept(_percept_text(angles).replace("(ax 0.00)", "(ax zero)", 1), JOINTS_22)


def test_effector_names_and_message():
    assert [effector_name(n) for n in ("hj1", "laj3", "rlj6", "llj7")] == ["he1", "lae3", "rle6", "lle7"]
    text = joint_velocity_message(("he1", "rle3"), np.array([0.5, -1.25]))
    assert text == "(he1 0.5)(rle3 -1.25)"
    from k2p.motion.errors import ConfigError

    with pytest.raises(ConfigError):
        joint_velocity_message(("he1",), np.array([np.nan]))


def test_frames_conversion():
    v = ss_to_ours(np.array([1.0, 2.0, 3.0]))  # X right, Y forward
    np.testing.assert_allclose(v, [2.0, -1.0, 3.0])
    # A robot facing field +x: the server's move turns its frame -90 deg about z, so its
    # forward axis Y points along field +x; our torso frame is then the identity.
    c, s = math.cos(-math.pi / 2), math.sin(-math.pi / 2)
    t = np.eye(4)
    t[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    np.testing.assert_allclose(body_rotation_ours(t), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(quat_wxyz(body_rotation_ours(t)), [1, 0, 0, 0], atol=1e-12)
    # 90 deg about x: quaternion (cos 45, sin 45, 0, 0)
    r = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    np.testing.assert_allclose(quat_wxyz(r), [math.sqrt(0.5), math.sqrt(0.5), 0, 0], atol=1e-12)


# ---- the scene graph ---------------------------------------------------------------------------


def _slt(pos, full=True) -> str:
    m = np.eye(4)
    m[:3, 3] = pos
    return "(SLT " + " ".join(f"{x:g}" for x in m.T.ravel()) + ")"


def _rsg(ball_pos, torso_pos) -> str:
    parts = "".join(
        f"(nd TRF {_slt(torso_pos if k == 0 else (k, 0, 0))}"
        f"(nd StaticMesh (load models/{'naobody0' if k == 0 else 'x'}.obj)))"
        for k in range(len(PART_NAMES_22))
    )
    return (
        "((time 1.5)(play_modes BeforeKickOff PlayOn)(play_mode 1))(RSG 0 1)("
        f"(nd TRF {_slt((0, 0, 0))}(nd Light))"
        f"(nd TRF {_slt(ball_pos)}(nd StaticMesh (load models/soccerball.obj)))"
        f"(nd TRF {_slt((0, 0, 0))}{parts}))"
    )


def _rds(ball_pos) -> str:
    parts = "".join("(nd(nd StaticMesh))" for _ in PART_NAMES_22)
    return f"((time 1.52))(RDS 0 1)((nd(nd))(nd {_slt(ball_pos)}(nd StaticMesh))(nd{parts}))"


def test_scene_graph_full_then_delta():
    scene = SceneGraph()
    snap = scene.update(_rsg((1.0, 2.0, 0.042), (-5.0, 0.0, 0.35)))
    assert snap.full and snap.game_time_s == 1.5 and scene.play_modes == ("BeforeKickOff", "PlayOn")
    np.testing.assert_allclose(snap.ball_world_ss[:3, 3], [1.0, 2.0, 0.042])
    assert list(snap.robot_parts) == list(PART_NAMES_22)
    np.testing.assert_allclose(snap.robot_parts["torso"][:3, 3], [-5.0, 0.0, 0.35])
    np.testing.assert_allclose(snap.robot_parts["rfoot"][:3, 3], [16.0, 0.0, 0.0])
    snap = scene.update(_rds((1.5, 2.0, 0.042)))
    assert not snap.full and snap.game_time_s == 1.52
    np.testing.assert_allclose(snap.ball_world_ss[:3, 3], [1.5, 2.0, 0.042])
    np.testing.assert_allclose(snap.robot_parts["torso"][:3, 3], [-5.0, 0.0, 0.35])  # unchanged: kept
    # a delta of another tree (a robot left) is ignored until the next full scene
    snap = scene.update("((time 1.54))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 9 9 9 1)(nd StaticMesh)))")
    np.testing.assert_allclose(snap.ball_world_ss[:3, 3], [1.5, 2.0, 0.042])


# ---- the server's scripts -------------------------------------------------------------------------


def test_server_scripts_are_copies_with_our_settings(tmp_path):
    share = tmp_path / "share"
    share.mkdir()
    (share / "rcssserver3d.rb").write_text(
        '$recordLogfile = true\n$enableRealTimeMode = true\nsparkSetupServer()\nrun "naosoccersim.rb"\n'
    )
    (share / "naosoccersim.rb").write_text(
        "addSoccerVar('RuleHalfTime', 5.0 * 60)\naddSoccerVar('BeamNoiseXY',0.05)\n"
        "addSoccerVar('BeamNoiseAngle',10.0)\n"
    )
    out = tmp_path / "run"
    out.mkdir()
    main_rb = write_scripts(ServerInstall(tmp_path / "rcssserver3d", share, ()), out).read_text()
    assert "$enableRealTimeMode = false" in main_rb and "$recordLogfile = false" in main_rb
    assert "$agentSyncMode = true" in main_rb and "$serverMultiThreadedMode = false" in main_rb
    assert main_rb.index("$agentSyncMode") < main_rb.index("sparkSetupServer")
    assert f'run "{out / "naosoccersim.rb"}"' in main_rb
    soccer = (out / "naosoccersim.rb").read_text()
    assert "addSoccerVar('BeamNoiseXY', 0.0)" in soccer and "addSoccerVar('RuleHalfTime', 1.0e9)" in soccer
    assert (share / "naosoccersim.rb").read_text().count("0.05") == 1  # the installed file is untouched


def test_no_server_names_build_script(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setenv("K2P_SIMSPARK_PREFIX", str(tmp_path / "nowhere"))
    monkeypatch.setattr("k2p.motion.simspark.server.DEFAULT_PREFIX", tmp_path / "default")
    with pytest.raises(ServerError, match="build.sh"):
        find_server()


def test_server_address_parse():
    assert ServerAddress.parse("example:3301", 3351) == ServerAddress("example", 3301, 3351)
    assert ServerAddress.parse("localhost") == ServerAddress("localhost", 3100, 3200)
    from k2p.motion.errors import ConfigError

    with pytest.raises(ConfigError):
        ServerAddress.parse("host:port")


# ---- failure paths against a fake server -----------------------------------------------------


class FakeServer:
    """Accepts one connection on loopback and does ``behaviour(conn)``."""

    def __init__(self, behaviour) -> None:
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(1)
        self.port = self.sock.getsockname()[1]
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._serve, args=(behaviour,), daemon=True)
        self.thread.start()

    def _serve(self, behaviour) -> None:
        conn, _ = self.sock.accept()
        try:
            behaviour(conn)
            self.done.wait(5)
        finally:
            conn.close()

    def close(self) -> None:
        self.done.set()
        self.sock.close()


@pytest.mark.parametrize(
    "behaviour, match",
    [
        (lambda c: c.sendall(b"\xff\xff\xff\xff garbage"), "length prefix"),
        (lambda c: c.close(), "closed"),
        (lambda c: None, "no message"),
        (lambda c: c.sendall(frame("(time (now 1))(HJ (n hj1")), "unclosed"),
    ],
)
def test_bad_servers_give_one_line_errors(behaviour, match):
    fake = FakeServer(behaviour)
    try:
        sock = MessageSocket("127.0.0.1", fake.port, timeout_s=0.5, what="agent connection")
        with pytest.raises(ServerError, match=match) as info:
            parse_percept(sock.receive(), JOINTS_22)
        assert "\n" not in str(info.value)
        sock.close()
    finally:
        fake.close()


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_eval_without_server_is_one_line_error(tmp_path, capsys):
    from k2p.motion.bench import bench_motion
    from k2p.motion.formats import save_motion

    path = tmp_path / "kick.kf.toml"
    save_motion(bench_motion(0), path)
    port = _closed_port()
    code = main(
        [
            "eval",
            str(path),
            "--sim",
            "simspark",
            "--server",
            f"127.0.0.1:{port}",
            "--monitor-port",
            str(port),
            "--trials",
            "1",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2
    errors = [line for line in err.splitlines() if ": error:" in line]
    assert "cannot open the monitor connection" in err and len(errors) == 1 and "Traceback" not in err


def test_eval_with_garbage_server_is_one_line_error(tmp_path, capsys):
    from k2p.motion.bench import bench_motion
    from k2p.motion.formats import save_motion

    path = tmp_path / "kick.kf.toml"
    save_motion(bench_motion(0), path)
    fake = FakeServer(lambda c: c.sendall(frame("(((")))
    try:
        code = main(
            [
                "eval",
                str(path),
                "--sim",
                "simspark",
                "--server",
                "127.0.0.1:1",
                "--monitor-port",
                str(fake.port),
                "--trials",
                "1",
            ]
        )
    finally:
        fake.close()
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if ": error:" in line]
    assert code == 2 and "malformed monitor message" in err and len(errors) == 1 and "Traceback" not in err
