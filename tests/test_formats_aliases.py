"""Joint alias tables against the reference tables (keyframe-formats.md §0.1, nao-model-facts §6.1)."""

from __future__ import annotations

import math
import re
from pathlib import Path

from _shared import REFERENCE

from k2p.motion.formats import aliases
from k2p.motion.joints import JOINTS_24, MIRROR_NEGATED, joint_info


def _table_rows(path: Path, first_header: str) -> list[list[str]]:
    text = path.read_text(encoding="utf-8")
    start = text.index(first_header)
    rows = []
    for line in text[start:].splitlines()[2:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip().replace("**", "") for c in line.strip("|").split("|")])
    return rows


def test_table_0_1_matches_every_alias_table():
    rows = _table_rows(REFERENCE / "keyframe-formats.md", "| perceptor / effector |")
    assert len(rows) == 24
    for perc, rng, ut, fcp_id, flip, magma, cols, ald in rows:
        joint = perc.split("/")[0].strip()
        assert joint in JOINTS_24
        lo, hi = (float(x) for x in re.match(r"(-?\d+)…(-?\d+)", rng).groups())
        info = joint_info(4, joint)
        assert abs(info.min_rad - math.radians(lo)) < 1e-12
        assert abs(info.max_rad - math.radians(hi)) < 1e-12
        assert aliases.UT_EFFECTORS[ut] == joint
        assert aliases.FCP_INDEX[int(fcp_id)] == joint
        assert (flip == "yes") == (joint in aliases.FCP_FLIPPED)
        assert aliases.MAGMA_NAMES[magma] == joint
        rn, ai = (c.strip() for c in cols.split("/"))
        assert aliases.AIUT_COLUMNS[int(ai) - 1] == joint
        if rn == "–":
            assert joint not in aliases.ROBONEWBIE_COLUMNS
        else:
            assert aliases.ROBONEWBIE_COLUMNS[int(rn) - 1] == joint
        if ald != "–":
            assert aliases.ALDEBARAN_NAMES[ald] == joint


def test_real_nao_signs_match_master_mapping():
    rows = _table_rows(REFERENCE / "nao-model-facts.md", "| SimSpark perc / eff | MAN #")
    checked = 0
    for row in rows:
        joint, real, sign = row[0].split("/")[0].strip(), row[7], row[8]
        if sign not in ("+", "−"):
            continue
        assert aliases.ALDEBARAN_NAMES[real] == joint
        assert (sign == "−") == (real in aliases.REAL_NAO_NEGATED)
        checked += 1
    assert checked == 21  # every joint but the toes and the right hip yaw-pitch


def test_dreamwing_columns_are_fcp_ids_2_to_23():
    assert aliases.DREAMWING_COLUMNS == tuple(aliases.FCP_INDEX[i] for i in range(2, 24))


def test_fcp_flip_makes_mirror_a_pure_swap():
    # In FCP's convention a physical mirror is an index swap (§0.2): the raw rule negates
    # exactly the joints where one side is flipped and the other not, besides both-negated
    # pairs that flip nothing (laj3/raj3: laj3 flipped; llj2/rlj2: rlj2 flipped ...).
    from k2p.motion.joints import mirror_name

    for j in JOINTS_24:
        if j.startswith("h"):
            continue
        flips = (j in aliases.FCP_FLIPPED) != (mirror_name(j) in aliases.FCP_FLIPPED)
        assert flips == (j in MIRROR_NEGATED), j


def test_every_alias_table_covers_the_24_joints_once():
    from k2p.motion.joints import JOINTS_24

    assert sorted(aliases.FCP_INDEX) == sorted(JOINTS_24)
    assert len(aliases.UT_EFFECTORS) == 24 and set(aliases.UT_EFFECTORS.values()) == set(JOINTS_24)
    assert len(aliases.MAGMA_NAMES) == 24 and set(aliases.MAGMA_NAMES.values()) == set(JOINTS_24)
