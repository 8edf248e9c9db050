"""Fuzzing every reader: random bytes and mutated real files give a K2PError or a valid motion,
never another exception or a hang. Fast: 100 + 100 cases per reader; slow: 10k + 10k."""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import pytest
from _formats_files import external, ut_params
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from k2p.motion import K2PError, KeyframeMotion
from k2p.motion.formats import FORMATS, ReadOptions, save_motion
from k2p.motion.formats.registry import get_format

SEEDS: dict[str, list[str]] = {
    "k2p": [],  # filled from a conversion below
    "ut": ["utaustinvilla/skills/kick.skl", "miracle3d/skills/slowpass.skl", "utaustinvilla/skills/stand.skl"],
    "fcp": ["fcportugal/slot/r0/Kick_Motion.xml", "fcportugal/slot/common/Squat.xml"],
    "robonewbie": ["robonewbie/kick_Rijeka2013.txt", "robonewbie/min max.txt"],
    "dreamwing": ["dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt"],
    "aiut": [],
    "magma": ["magma/Celebrate.mfb", "magma/TurnHead.mfb"],
    "bhuman-mof": ["spl-bhuman/Config/mof/sitDown.mof"],
    "runswift-pos": ["spl-runswift/pos/getupFront.pos"],
}
AIUT = (
    b"500 0 0 -84 0 -67 -52 0 0 12 -26 20 0 0 0 12 -26 20 0 -84 0 67 52 25 45\n"
    b"200 0 0 -84 0 -67 -52 0 10 12 -130 47 -10 0 10 12 -26 23 -10 -84 0 67 52 52 52\n"
)
SPECIAL = [
    b"nan",
    b"inf",
    b"-inf",
    b"1e999",
    b"-0",
    b"0",
    b"",
    b"((((",
    b")",
    b"$",
    b"$kick_p1",
    b"--",
    b"end",
    b"\x00",
    b"\xff\xfe",
    b"99999999999999999999",
    b"<",
    b"&lol;",
    b"[[frame]]",
    b"=",
    b"\n",
    b"\t",
    b"#",
    b"//",
    b'"',
    b"!",
    b"-",
    b"*",
    b"1e-320",
    b"(",
    b"ENDSTATE",
    b"STARTSTATE",
]
MAX_CASE_S = 5.0
"""CPU seconds per case (process time, so a loaded machine does not make it flaky)."""


def _seeds(tmp_dir: Path) -> dict[str, list[bytes]]:
    out = {name: [external(rel).read_bytes() for rel in rels] for name, rels in SEEDS.items()}
    out["aiut"] = [AIUT]
    from k2p.motion.formats import load_motion

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = load_motion(external("utaustinvilla/skills/kick.skl"), params=ut_params(0))
    save_motion(m, tmp_dir / "kick.kf.toml")
    out["k2p"] = [(tmp_dir / "kick.kf.toml").read_bytes()]
    return out


@st.composite
def mutated(draw, seeds: list[bytes]) -> bytes:
    data = bytearray(draw(st.sampled_from(seeds)))
    for _ in range(draw(st.integers(1, 6))):
        op = draw(st.integers(0, 5))
        pos = draw(st.integers(0, len(data)))
        if op == 0 and data:  # flip a byte
            pos = min(pos, len(data) - 1)
            data[pos] = draw(st.integers(0, 255))
        elif op == 1:  # insert a special token
            data[pos:pos] = draw(st.sampled_from(SPECIAL))
        elif op == 2:  # delete a range
            data[pos : pos + draw(st.integers(1, 40))] = b""
        elif op == 3:  # duplicate a line
            lines = bytes(data).split(b"\n")
            i = draw(st.integers(0, len(lines) - 1))
            lines.insert(i, lines[i])
            data = bytearray(b"\n".join(lines))
        elif op == 4:  # replace a number-ish token
            text = bytes(data)
            digits = [i for i in range(len(text)) if 48 <= text[i] <= 57]
            if digits:
                i = digits[draw(st.integers(0, len(digits) - 1))]
                data[i : i + 1] = draw(st.sampled_from(SPECIAL))
        else:  # truncate
            data = data[:pos]
    return bytes(data)


def _check(name: str, data: bytes, tmp_dir: Path) -> None:
    spec = get_format(name)
    ext = {
        "k2p": ".kf.toml",
        "ut": ".skl",
        "fcp": ".xml",
        "magma": ".mfb",
        "bhuman-mof": ".mof",
        "runswift-pos": ".pos",
    }.get(name, ".txt")
    path = tmp_dir / f"fuzz{ext}"
    start = time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            motion = spec.read(data, path, ReadOptions())
        except K2PError as exc:
            text = str(exc)
            assert "\n" not in text and len(text) < 2000
        else:
            assert isinstance(motion, KeyframeMotion)
    assert time.process_time() - start < MAX_CASE_S, "reader used too much CPU time (a hang?)"


def _fuzz_test(name: str, n: int):
    def run(tmp_path_factory):
        tmp = tmp_path_factory.mktemp(f"fuzz_{name}")
        seeds = _seeds(tmp)[name]
        cfg = settings(
            max_examples=n, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck)
        )

        @cfg
        @given(st.binary(max_size=2000))
        def random_bytes(data):
            _check(name, data, tmp)

        @cfg
        @given(mutated(seeds))
        def mutations(data):
            _check(name, data, tmp)

        random_bytes()
        mutations()

    return run


@pytest.mark.parametrize("name", list(FORMATS))
def test_fuzz_fast(name, tmp_path_factory):
    _fuzz_test(name, 100)(tmp_path_factory)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(FORMATS))
def test_fuzz_10k(name, tmp_path_factory):
    _fuzz_test(name, 10_000)(tmp_path_factory)


@settings(max_examples=200, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(
    st.sampled_from([".txt", ".skl", ".xml", ".kf.toml", ".toml", ".mfb", ".mof", ".pos", ".dat", ""]),
    st.binary(max_size=600) | st.sampled_from([AIUT, AIUT.replace(b" 25 45", b""), b"1 " + b"0 " * 22]),
)
def test_fuzz_detection_and_load_motion(ext, data):
    import tempfile

    from k2p.motion.formats import load_motion

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"x{ext}"
        path.write_bytes(data)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                assert isinstance(load_motion(path), KeyframeMotion)
            except K2PError as exc:
                assert "\n" not in str(exc)
