"""The viewer in a real browser: headless Chromium opens it, the scene appears with every
source's colour, moving the timeline (server side) changes the picture where the sources are."""

from __future__ import annotations

import numpy as np
import pytest
from _shared import EXTERNAL

from k2p.motion.sources import SourceOptions, load_source
from k2p.motion.viewer import KickViewer, simulate_source, update_rate
from k2p.motion.viewer.browser import (
    HeadlessChromium,
    changed_fraction,
    color_mask,
    scene_drawn,
    scene_region,
    source_pixels,
)
from k2p.motion.viewer.layout import PALETTE
from k2p.motion.world import WorldConfig

FCP_KICK_T4 = EXTERNAL / "fcportugal" / "slot" / "r4" / "Kick_Motion.xml"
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
        # The reference picture: at step 0 as the timeline sets it (the page's first frames may
        # still lack the step label, whose line shifts the scene by a pixel), once settled.
        viewer.show_step(0)
        first = _settled(browser)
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
        # (a loose pixel bound: shadows and anti-aliasing settle over a few frames, and after the
        # round trip the scene's edges may sit a sub-pixel off, which alone changes 1.1-1.6 % of
        # its pixels, measured; the colour counts below are the real check)
        back = browser.wait_for(lambda image: _changed(first, image) < 0.03, timeout_s=30)
        assert source_pixels(back, colors) == pytest.approx(counts, rel=0.1, abs=30)

        rate = update_rate(viewer, 200)  # with a real client connected
        assert rate > 0


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_viewer_is_legible_at_1280x720():
    """Four sources (two with the same file name): the panel is there with the first picture of
    the scene, every source's numbers are visible at once, the legend's colour is the robot's,
    every robot carries its name and no white strip shows above the field."""
    from k2p.motion.viewer.names import distinct_names

    paths = (*KICKS, FCP_KICK_T4)
    loaded = [load_source(path, SourceOptions(robot_type=4 if path == FCP_KICK_T4 else 0)) for path in paths]
    names = distinct_names([s.name for s in loaded], paths)
    sources = [
        simulate_source(n, s.make_policy, WorldConfig(robot_type=s.robot_type), seed=0)
        for n, s in zip(names, loaded, strict=True)
    ]
    assert names[0] != names[3] and names[0].endswith("Kick_Motion")
    with KickViewer(sources, port=0) as viewer, HeadlessChromium(1280, 720) as browser:
        browser.open(viewer.url)
        # the panel's table is in the page no later than the first picture that shows the scene
        seen: list[int] = []

        def scene_shown(image: np.ndarray) -> bool:
            seen.append(int(browser.evaluate("document.querySelectorAll('#k2p-stats tr[id]').length") or 0))
            return scene_drawn(image, viewer)

        browser.wait_for(scene_shown, timeout_s=120)
        assert seen[-1] == len(sources), seen
        shot = _settled(browser)

        # every source's row of numbers is on screen, not scrolled away or covered
        for i in range(len(sources)):
            assert browser.evaluate(_ROW_VISIBLE.replace("ROW", f"k2p-row-{i}")), i

        # the legend's swatch and the robot have the same hue
        for i, lane in enumerate(viewer.lanes):
            x, y = browser.evaluate(_CENTRE.replace("ID", f"k2p-swatch-{i}"))
            swatch_hue = _hue(shot[int(y), int(x)].reshape(1, 1, 3))[0, 0]
            scene = scene_region(shot)
            hue = _hue(scene)
            near = _hue_distance(hue, swatch_hue) < 20
            robot = near & color_mask(scene, lane.color, hue_tol_deg=20)
            assert robot.sum() > 150, (i, robot.sum())
            robot_hue = swatch_hue + float(np.median(_signed_hue_difference(hue[robot], swatch_hue)))
            assert _hue_distance(np.array(robot_hue), swatch_hue) < 8, (i, lane.color, swatch_hue, robot_hue)

        # no white strip: the top rows of the scene are the field's green
        top = scene_region(shot)[:12]
        assert color_mask(top, (60, 160, 60), hue_tol_deg=20).mean() > 0.95

        # the names: hiding them changes the picture in one place per robot, where dark text was
        viewer.show_labels(False)
        bare = browser.wait_for(lambda image: _changed(shot, image) > 0.0005, timeout_s=30)
        bare = _settled(browser)
        text_before, text_after = _text_pixels(shot), _text_pixels(bare)
        assert text_before.sum() > 40 * len(sources) and text_after.sum() < 0.2 * text_before.sum()
        from scipy import ndimage

        blobs, n = ndimage.label(ndimage.binary_dilation(text_before & ~text_after, iterations=6))
        sizes = np.bincount(blobs.ravel())[1:]
        assert (sizes > 200).sum() >= len(sources), sorted(sizes)


_ROW_VISIBLE = """(() => { const e = document.getElementById('ROW'); if (!e) return false;
  const r = e.getBoundingClientRect();
  if (r.top < 0 || r.bottom > window.innerHeight || r.height === 0) return false;
  const hit = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
  return hit !== null && e.contains(hit); })()"""
_CENTRE = """(() => { const r = document.getElementById('ID').getBoundingClientRect();
  return [r.left + r.width / 2, r.top + r.height / 2]; })()"""


def _hue(image: np.ndarray) -> np.ndarray:
    from k2p.motion.viewer.browser import _hsv

    return _hsv(np.asarray(image, dtype=float) / 255.0)[0]


def _signed_hue_difference(hue: np.ndarray, ref: float) -> np.ndarray:
    return (np.asarray(hue) - ref + 180.0) % 360.0 - 180.0


def _hue_distance(hue: np.ndarray, ref: float) -> np.ndarray:
    return np.abs(_signed_hue_difference(hue, ref))


def _text_pixels(image: np.ndarray) -> np.ndarray:
    """Dark grey pixels of the scene: the labels' black text (shadows and dark shades keep a hue)."""
    img = scene_region(image).astype(int)
    return (img.max(axis=-1) < 90) & (img.max(axis=-1) - img.min(axis=-1) < 25)


def _settled(browser: HeadlessChromium, timeout_s: float = 60.0) -> np.ndarray:
    return browser.settled(timeout_s)


def _changed(a: np.ndarray, b: np.ndarray) -> float:
    return changed_fraction(a, b)
