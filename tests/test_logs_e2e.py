"""End to end through a monitor log (slow): UT's kick -> rollout -> SimSpark log -> log-import ->
clone -> eval (docs/logs.md): the imported keyframes kick about as far as the original (115 % over
100 kicks, 102 % over these 20) and stand; their clone stands too and kicks further than the
original (130 % over 100 kicks, 117 % over these 20), so it is not within 10 % of it."""

from __future__ import annotations

import json

import pytest
from _formats_files import external, ut_params
from _logs_files import ut_kick_rollout

from k2p.cli import main
from k2p.motion.logs import write_log


@pytest.mark.slow
def test_an_imported_kick_kicks_like_the_original_and_its_clone_goes_further(tmp_path, capsys):
    log = tmp_path / "ut.log"
    write_log(ut_kick_rollout(0, 5.0), log)
    assert main(["log-import", str(log), "--kicks-only", "-o", str(tmp_path / "import"), "--json"]) == 0
    (kick,) = json.loads(capsys.readouterr().out)["kicks"]
    keyframes, dataset = kick["files"]
    assert main(["clone", dataset, "-o", str(tmp_path / "clone.pt"), "--json"]) == 0
    capsys.readouterr()
    common = ["--trials", "20", "--workers", "2", "--json"]
    params = [str(p) for p in ut_params(0)]
    assert (
        main(
            [
                "eval",
                str(external("utaustinvilla/skills/kick.skl")),
                "--params",
                *params,
                "--skill",
                "SKILL_KICK_RIGHT_LEG",
                "--robot-type",
                "0",
                *common,
            ]
        )
        == 0
    )
    original = json.loads(capsys.readouterr().out)
    assert main(["eval", keyframes, *common]) == 0
    imported = json.loads(capsys.readouterr().out)
    assert main(["eval", str(tmp_path / "clone.pt"), *common]) == 0
    clone = json.loads(capsys.readouterr().out)
    assert original["distance_mean_m"] > 3.0 and original["fall_rate"] == 0.0, original
    assert 0.9 <= imported["distance_mean_m"] / original["distance_mean_m"] <= 1.25, (original, imported)
    assert imported["fall_rate"] <= 0.1, imported
    ratio = clone["distance_mean_m"] / original["distance_mean_m"]
    assert 1.05 <= ratio <= 1.5 and clone["fall_rate"] <= 0.1, (original, clone)
