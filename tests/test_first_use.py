"""What a team hits on first use: the README's commands on files k2p has never seen. Every
command says what it picked, keeps what the formats can hold, fails with one line naming the
real culprit (file, line, parameter) before doing any work, and never leaks a library's advice."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from _formats_files import EXTERNAL, PARAMS, external

from k2p.cli import build_parser, main
from k2p.motion.formats import FormatWarning, load_motion, mirror_motion, save_motion
from k2p.motion.formats.registry import writable_formats

REPO = Path(__file__).resolve().parents[1]
OUR_KICK = REPO / "keyframes" / "k2p_kick_right.kf.toml"
UT_KICK = EXTERNAL / "utaustinvilla" / "skills" / "kick.skl"
UT_PARAMS = [str(PARAMS / "defaultParams.txt"), str(PARAMS / "defaultParams_t0.txt")]
LEAKS = ("Traceback", "weights_only", "Weights only", "allow_pickle", "inline_container", "PytorchStreamReader")


def _run(capsys, *argv) -> tuple[int, str, str]:
    rc = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return rc, captured.out, captured.err


def _one_line_error(capsys, *argv, match: str) -> str:
    rc, _, err = _run(capsys, *argv)
    assert rc == 2, err
    lines = [ln for ln in err.strip().splitlines() if "warning:" not in ln and "note:" not in ln]
    assert len(lines) == 1, err
    assert not any(leak in err for leak in LEAKS), err
    assert match in lines[0], lines[0]
    return lines[0]


# ---- 1: which skill, which foot --------------------------------------------------------------


def test_eval_of_a_ut_file_says_which_skill_and_foot_and_kicks_the_left_ball(capsys):
    rc, out, err = _run(capsys, "eval", UT_KICK, "--params", *UT_PARAMS, "--trials", "2", "--workers", "2", "--json")
    assert rc == 0, err
    assert "note:" in err and "skill SKILL_KICK_LEFT_LEG, the first of 2" in err and "SKILL_KICK_RIGHT_LEG" in err
    assert "ball in front of the left foot (found from the motion" in err
    report = json.loads(out)
    assert report["foot"] == "left"
    assert report["accuracy"] == 1.0 and report["distance_mean_m"] > 4.0  # not 7 %, 0.18 m


def test_eval_warns_when_the_offset_range_puts_balls_inside_the_foot(capsys):
    """--ball-offset 0.06 is wider than the 3 cm gap before the toe: the warning counts the
    balls that start inside the foot; at the default ±2 cm there is none."""
    from k2p.commands._options import say_balls_inside
    from k2p.motion.evaluate import TrialSetup
    from k2p.motion.world.ball_start import balls_inside_robot
    from k2p.motion.world.config import WorldConfig

    wide = WorldConfig(ball_offset_range_m=0.06)
    say_balls_inside("eval", wide, 100, 0, TrialSetup("right"))
    n = len(balls_inside_robot(wide, 100, 0))
    assert capsys.readouterr().err.startswith(f"k2p eval: warning: {n} of the 100 balls start inside the right foot")
    say_balls_inside("eval", WorldConfig(), 100, 0, TrialSetup("right"))
    assert capsys.readouterr().err == ""


def test_info_says_which_foot_kicks(capsys):
    rc, out, _ = _run(capsys, "info", external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Left.txt"), "--json")
    assert rc == 0 and json.loads(out)["kicking_foot"].startswith("left")


# ---- 2: converted files keep the robot type (and every field the format holds) ----------------


def test_convert_keeps_the_robot_type(tmp_path, capsys):
    out = tmp_path / "r4.xml"  # not in an rN folder: the type must come from the file itself
    assert _run(capsys, "convert", external("fcportugal/slot/r4/Kick_Motion.xml"), "-o", out)[0] == 0
    rc, text, _ = _run(capsys, "info", out, "--json")
    assert rc == 0 and json.loads(text)["robot_type"] == 4


@pytest.mark.parametrize(
    "rel, kw",
    [
        ("fcportugal/slot/r4/Kick_Motion.xml", {}),
        ("utaustinvilla/skills/kick.skl", {"params": [PARAMS / "defaultParams.txt", PARAMS / "defaultParams_t4.txt"]}),
        ("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt", {}),
        ("miracle3d/skills/dajiao_master.skl", {"robot_type": 4}),
    ],
)
def test_every_writer_keeps_every_field_its_format_holds(tmp_path, rel, kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        motion = load_motion(external(rel), **kw)
        for fmt in writable_formats():
            out = tmp_path / {"k2p": "m.kf.toml", "ut": "m.skl", "fcp": "m.xml"}[fmt]
            save_motion(motion, out, fmt=fmt)
            back = load_motion(out)  # no --robot-type, no rN folder, no parameter-file name
            assert back.robot_type == motion.robot_type, fmt
            assert [f.targets_rad for f in back.frames] == [f.targets_rad for f in motion.frames], fmt
            if fmt == "ut":
                assert back.name.startswith("SKILL_")
                assert [f.scales for f in back.frames] == [f.scales for f in motion.frames]
            else:
                assert back.name == motion.name, fmt
            if back.execution == motion.execution and (fmt != "ut" or motion.name.startswith("SKILL_")):
                assert back == motion, fmt  # all of it: frames, durations, scales, type, execution, name


# ---- 3: no tracebacks, outputs checked before the work ---------------------------------------


@pytest.fixture
def bad_npz(tmp_path):
    good = tmp_path / "good.npz"
    np.savez(good, header=np.array(json.dumps({"kind": "rollout"})), x=np.arange(1000.0))
    cut = tmp_path / "cut.npz"
    cut.write_bytes(good.read_bytes()[:300])
    pickled = tmp_path / "pickled.npz"
    np.savez(pickled, header=np.array([{"kind": "dataset"}], dtype=object))
    return cut, pickled


@pytest.mark.parametrize("command", ["info", "view", "clone"])
def test_truncated_or_pickled_npz_is_one_line(command, bad_npz, tmp_path, capsys):
    for path in bad_npz:
        argv = [command, path] + (["-o", tmp_path / "c.pt"] if command == "clone" else [])
        _one_line_error(capsys, *argv, match=path.name)


class Opaque:
    """A class torch's weights-only loader refuses."""


def test_truncated_and_pickled_checkpoints_say_what_is_wrong_in_our_words(tmp_path, capsys):
    pickled = tmp_path / "evil.pt"
    pickled.write_bytes(pickle.dumps({"kind": "k2p-clone", "x": Opaque()}))
    truncated = tmp_path / "cut.pt"
    truncated.write_bytes(b"PK\x03\x04" + b"\0" * 40)
    for path in (pickled, truncated):
        for command in ("info", "eval", "export"):
            argv = [command, path] + (["-o", tmp_path / "x.onnx"] if command == "export" else [])
            _one_line_error(capsys, *argv, match=path.name)


@pytest.mark.parametrize("command", ["dataset", "convert", "clone"])
def test_output_that_is_a_folder_is_refused_before_any_work(command, tmp_path, capsys, monkeypatch):
    folder = tmp_path / "out.npz" if command != "clone" else tmp_path / "out.pt"
    folder = tmp_path / ("out.pt" if command == "clone" else "out.npz" if command == "dataset" else "out.xml")
    folder.mkdir()
    import k2p.motion.formats as formats

    def no_work(*a, **k):
        raise AssertionError("work started before the output was checked")

    monkeypatch.setattr(formats, "load_motion", no_work)
    source = tmp_path / "missing.npz" if command == "clone" else OUR_KICK
    _one_line_error(capsys, command, source, "-o", folder, match="is a folder")


def test_unwritable_outputs_are_one_line(tmp_path, capsys):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    _one_line_error(capsys, "convert", OUR_KICK, "-o", blocker / "sub" / "out.xml", match="is a file, not a folder")
    _one_line_error(capsys, "dataset", OUR_KICK, "-o", blocker / "out.npz", match="is a file, not a folder")


def test_bench_refuses_zero_seconds(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["bench", "--seconds", "0"])
    assert exc.value.code == 2
    assert "positive number of seconds" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["bench", "--train", "--rounds", "0"])
    assert exc.value.code == 2
    assert "at least one round" in capsys.readouterr().err
    assert main(["bench", "--rounds", "2", "--no-simspark"]) == 2  # before anything is measured
    assert capsys.readouterr().err.strip() == "k2p bench: error: --rounds repeats the --train measurement; add --train"


# ---- 4: errors that point at the real culprit ------------------------------------------------


def test_a_broken_txt_is_reported_at_its_line_with_its_format(tmp_path, capsys):
    lines = external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt").read_text().splitlines()
    lines[4] = lines[4].replace("0.02 ", "0.02 abc ", 1)
    broken = tmp_path / "broken.txt"
    broken.write_text("\n".join(lines) + "\n")
    for command in ("info", "eval", "view"):
        err = _one_line_error(capsys, command, broken, match="broken.txt:5:")
        assert "DreamWing" in err and "ambiguous" not in err
    # --from exists on every command that reads a keyframe file
    err = _one_line_error(capsys, "eval", broken, "--from", "robonewbie", match="broken.txt:")
    assert "ambiguous" not in err


def test_a_bad_value_in_a_parameter_file_names_that_file_line_and_parameter(tmp_path, capsys):
    text = (PARAMS / "defaultParams.txt").read_text().splitlines()
    n = next(i for i, ln in enumerate(text) if ln.startswith("kick_p1\t"))
    text[n] = "kick_p1\tx19.5"
    bad = tmp_path / "params.txt"
    bad.write_text("\n".join(text) + "\n")
    err = _one_line_error(capsys, "info", UT_KICK, "--params", bad, UT_PARAMS[1], match=f"params.txt:{n + 1}:")
    assert "kick_p1" in err and "kick.skl:89" in err


def test_info_on_a_parameter_file_says_what_it_is(capsys):
    _one_line_error(capsys, "info", PARAMS / "defaultParams.txt", match="UT parameter file")


def test_export_of_a_folder_says_folder(tmp_path, capsys):
    _one_line_error(capsys, "export", tmp_path, "-o", tmp_path / "x.onnx", match="is a folder")


# ---- 5: nothing changes silently --------------------------------------------------------------


SKILL = "STARTSKILL SKILL_A\nSTARTSTATE\nsettar EFF_LL3 -$a end\nwait {wait} end\nENDSTATE\nENDSKILL\n"


def test_negative_wait_and_minus_of_a_negative_parameter_are_warned_with_file_and_line(tmp_path):
    skill = tmp_path / "a.skl"
    skill.write_text(SKILL.format(wait="-0.1"))
    params = tmp_path / "p.txt"
    params.write_text("a\t-84.2\n")
    with pytest.warns(FormatWarning) as record:
        m = load_motion(skill, params=[params])
    texts = [str(w.message) for w in record]
    assert any("a.skl:4:" in t and "wait -0.1 s is negative" in t for t in texts), texts
    assert any("a.skl:3:" in t and "reads as --84.2 = +84.2" in t and "p.txt:1" in t for t in texts), texts
    assert m.frames[0].targets_rad["llj3"] == pytest.approx(np.radians(84.2))


def test_a_parameter_file_that_is_not_text_is_an_error_naming_it(tmp_path, capsys):
    obfuscated = tmp_path / "params.bin.txt"
    obfuscated.write_text("U2FsdGVkX1+3kHHkq8Y0cGt6cX1jb2RlZA==\nQWJjZGVmZ2hpamtsbW5vcA==\n")
    _one_line_error(capsys, "info", UT_KICK, "--params", obfuscated, match="params.bin.txt:1: no parameter line")


def test_repeated_params_flags_accumulate(capsys):
    rc, out, err = _run(capsys, "info", UT_KICK, "--params", UT_PARAMS[0], "--params", UT_PARAMS[1], "--json")
    assert rc == 0, err
    assert json.loads(out)["robot_type"] == 0
    args = build_parser("eval").parse_args(["eval", "x", "--params", "a", "--params", "b", "c"])
    assert [str(p) for p in args.params] == ["a", "b", "c"]


# ---- 6: outputs of the wrong kind --------------------------------------------------------------


def test_outputs_of_the_wrong_kind_are_refused_before_any_work(tmp_path, capsys):
    _one_line_error(capsys, "clone", tmp_path / "missing.npz", "-o", tmp_path / "out.onnx", match="k2p export")
    _one_line_error(capsys, "dataset", OUR_KICK, "-o", tmp_path / "out.csv", match="written as .npz")
    _one_line_error(
        capsys,
        "export",
        tmp_path / "missing.pt",
        "-o",
        tmp_path / "x.kf.toml",
        "--to",
        "onnx",
        match="--to onnx writes an .onnx file",
    )
    assert not list(tmp_path.iterdir())


# ---- 7: summaries that agree with themselves ------------------------------------------------


def test_info_warnings_count_every_problem_listed(capsys):
    rc, out, _ = _run(capsys, "info", UT_KICK, "--params", *UT_PARAMS)
    assert rc == 0
    assert "beyond_speed_limit: " in out and "warnings: none" not in out
    info = json.loads(_run(capsys, "info", UT_KICK, "--params", *UT_PARAMS, "--json")[1])
    assert any("beyond_joint_range" in w for w in info["warnings"])


def test_mirroring_swaps_left_and_right_in_the_name():
    m = load_motion(external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt"))
    assert mirror_motion(m).name == "Kick_15M_t0_Left"
    assert mirror_motion(load_motion(OUR_KICK)).name == "k2p_kick_left"


def test_ut_writer_names_the_skill_skill_something(tmp_path):
    save_motion(load_motion(OUR_KICK), tmp_path / "k.skl")
    assert "STARTSKILL SKILL_K2P_KICK_RIGHT\n" in (tmp_path / "k.skl").read_text()


@pytest.fixture(scope="module")
def small_clone(tmp_path_factory):
    import contextlib
    import io

    folder = tmp_path_factory.mktemp("small")
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert main(["dataset", str(OUR_KICK), "-o", str(folder / "d.npz")]) == 0
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            assert main(["clone", str(folder / "d.npz"), "-o", str(folder / "c.pt"), "--epochs", "50"]) == 0
        assert main(["export", str(folder / "c.pt"), "-o", str(folder / "c.onnx"), "--to", "onnx"]) == 0
    return folder, out.getvalue()


def test_clone_says_why_it_stopped(small_clone):
    _, summary = small_clone
    assert "NOT reached" not in summary
    assert "ran to the 50-epoch limit before the stop bounds (mean" in summary


def test_info_describes_an_onnx_file_eval_takes(small_clone, capsys):
    folder, _ = small_clone
    rc, out, err = _run(capsys, "info", folder / "c.onnx", "--json")
    assert rc == 0, err
    info = json.loads(out)
    assert info["kind"] == "onnx" and info["architecture"] == "type 0, input time, 1-75-50-23"


# ---- 9 and [M] 6: the README, --version, shared options -----------------------------------------


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip().startswith("k2p 0.")


def test_readme_tells_a_new_user_how_to_start():
    text = (REPO / "README.md").read_text()
    assert "source .venv/bin/activate" in text and ".venv/bin/k2p" in text
    assert "not shipped" in text and "keyframes/k2p_kick_right.kf.toml" in text
    assert "k2p --version" in text


def test_eval_help_names_every_source_kind(capsys):
    with pytest.raises(SystemExit):
        main(["eval", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert ".pt" in help_text and ".onnx" in help_text


def test_shared_options_are_defined_once_with_the_configs_defaults():
    from k2p.imitation.train import TrainConfig
    from k2p.motion.evaluate import Protocol
    from k2p.motion.world import WorldConfig

    for command in ("eval", "view"):
        args = build_parser(command).parse_args([command, "x"])
        assert args.ball_offset == WorldConfig().ball_offset_range_m
        assert (args.foot, args.start, args.after) == (Protocol().foot, Protocol().start, Protocol().after)
        assert args.sim == "mujoco"
    for command in ("eval", "view", "info", "convert", "dataset"):
        argv = [command, "x"] + (["-o", "y.npz"] if command in ("convert", "dataset") else [])
        args = build_parser(command).parse_args(argv)
        assert (args.params, args.skill, args.robot_type, args.strict, args.fmt) == ([], None, None, False, None)
    args = build_parser("clone").parse_args(["clone", "d.npz", "-o", "c.pt"])
    config = TrainConfig()
    assert (args.epochs, args.target_mae, args.target_max_error, args.lr) == (
        config.epochs,
        config.target_mae_rad,
        config.target_max_error_rad,
        config.lr,
    )


def test_the_source_registry_lives_in_the_library_and_keyframes_never_import_torch():
    code = (
        "import sys\n"
        "from k2p.motion.sources import kinds, load_source\n"
        f"s = load_source({str(OUR_KICK)!r})\n"
        "assert s.kind == 'keyframes' and s.robot_type == 0\n"
        "assert {k.name for k in kinds()} >= {'checkpoint', 'onnx'}\n"
        "assert 'torch' not in sys.modules, 'torch imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_the_tests_without_the_shared_folder_end_in_one_line_that_says_where_to_put_it(tmp_path):
    """A checkout cloned away from ``shared/`` used to fail 135 tests with "no such file"."""
    env = {**os.environ, "K2P_SHARED": str(tmp_path / "nowhere")}
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(REPO / "tests" / "test_first_use.py")],
        capture_output=True,
        text=True,
        cwd=REPO,
        env=env,
    )
    assert run.returncode == 4
    lines = [line for line in (run.stdout + run.stderr).splitlines() if line.strip()]
    assert lines == [
        f"ERROR: no {tmp_path / 'nowhere' / 'external-keyframes'}: the tests read other teams' files from "
        f"the shared/ folder; clone k2p beside it or set K2P_SHARED=/path/to/shared (now {tmp_path / 'nowhere'})"
    ]
