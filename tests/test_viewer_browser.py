"""The viewer in a real browser: headless Chromium opens it, the scene appears with every
source's colour, moving the timeline (server side) changes the picture where the sources are."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from k2p.motion.viewer import KickViewer, simulate_source, update_rate
from k2p.motion.viewer.browser import (
    HeadlessChromium,
    color_mask,
    scene_drawn,
    scene_region,
    source_pixels,
)
from k2p.motion.viewer.layout import PALETTE
from k2p.motion.world import WorldConfig
from k2p.motion.sources import SourceOptions, load_source

EXTERNAL = Path(__file__).resolve().parents[1].parent / "shared" / "external-keyframes"
KICKS = (
    EXTERNAL / "fcportugal" / "slot" / "r0" / "Kick_Motion.xml",
    EXTERNAL / "dreamwing3d" / "Apollo_Open_Motion" / "Kick_15M_t0_Right.txt",
    EXTERNAL / "robonewbie" / "kick_Rijeka2013.txt",
)

pytestmark = pytest.mark.browser  # skipped without Chromium, a failure under CI=true (conftest.py)


def test_color_mask_counts_shaded_colours_only():
    red = np.array(PALETTE[0])
    image = np.zeros((4, 4, 3), dtype=np.uint8)
    image[0, 0] = red  # the colour itself
    image[0, 1] = (red * 0.6).astype(np.uint8)  # in shadow
    image[0, 2] = (red + 0.5 * (255 - red)).astype(np.uint8)  # lit: less saturated, same hue
    image[1, 0] = (60, 160, 60)  # the field
    image[1, 1] = (250, 250, 250)  # lines, ball
    image[1, 2] = PALETTE[1]  # another source
    mask = color_mask(image, PALETTE[0])
    assert mask[0, :3].all() and mask.sum() == 3


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_viewer_in_headless_chromium():
    sources = []
    for path in KICKS:
        s = load_source(path, SourceOptions(robot_type=0))
        name, make_policy, robot_type = s.name, s.make_policy, s.robot_type
        sources.append(simulate_source(name, make_policy, WorldConfig(robot_type=robot_type), seed=0))
    colors = [PALETTE[i] for i in range(len(sources))]
    unused = PALETTE[4]  # cyan: no source has it, so the count must stay near zero
    with KickViewer(sources, port=0) as viewer, HeadlessChromium(1280, 720) as browser:
        browser.open(viewer.url)
        browser.wait_for(lambda image: scene_drawn(image, viewer), timeout_s=45)
        first = _settled(browser)  # the reference picture, once the page has stopped changing
        counts = source_pixels(first, colors)
        assert min(counts) >= 150, counts
        assert int(color_mask(scene_region(first), unused).sum()) < 20
        # the scene sits on the field: a big green area, white lines, the three white balls
        green = color_mask(scene_region(first), (60, 160, 60), hue_tol_deg=20)
        assert green.mean() > 0.3

        # the timeline, moved server side, moves the robots and balls in the browser's picture
        viewer.show_step(75)
        moved = browser.wait_for(lambda image: _changed(first, image) > 0.004, timeout_s=15)
        assert scene_drawn(moved, viewer)
        for color in colors:  # each source's own pixels moved (its robot's pose changed)
            a, b = color_mask(scene_region(first), color), color_mask(scene_region(moved), color)
            assert (a ^ b).sum() > 50, color
        # and back: step 0 looks as at first (same pose, the trail gone)
        viewer.show_step(0)
        # (a loose pixel bound: shadows and anti-aliasing settle over a few frames; the colour
        # counts below are the real check)
        back = browser.wait_for(lambda image: _changed(first, image) < 0.01, timeout_s=30)
        assert source_pixels(back, colors) == pytest.approx(counts, rel=0.1, abs=30)

        rate = update_rate(viewer, 200)  # with a real client connected
        assert rate > 0


def _settled(browser: HeadlessChromium, timeout_s: float = 30.0) -> np.ndarray:
    """A screenshot equal (to 0.1 % of the scene pixels) to the one taken just before it."""
    shots = [browser.screenshot()]

    def unchanged(image: np.ndarray) -> bool:
        shots.append(image)
        return _changed(shots[-2], image) < 0.001

    return browser.wait_for(unchanged, timeout_s)


def _changed(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of scene pixels that changed by more than a little."""
    d = np.abs(scene_region(a).astype(int) - scene_region(b).astype(int)).sum(axis=-1)
    return float((d > 40).mean())
