"""Headless Chromium over the DevTools protocol: open the viewer, wait for the scene, screenshot.

For tests, docs screenshots (`k2p view --screenshot`) and measuring the viewer with a real client;
no display needed. Chromium runs with software WebGL (SwiftShader), a fresh profile in a
temporary directory, no network services, and is killed when the context ends. The protocol
client is a few lines over ``websockets`` (a viser dependency).
"""

from __future__ import annotations

import asyncio
import base64
import io
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from collections.abc import Callable
from pathlib import Path
from typing import Any

import imageio.v3 as iio
import numpy as np
import websockets

from ..errors import K2PError
from ..ports import free_port

CHROMIUM_NAMES: tuple[str, ...] = ("chromium", "chromium-browser", "google-chrome", "chrome")
CALL_TIMEOUT_S: float = 120.0
"""Longest wait for one DevTools answer: a screenshot of a WebGL page under software rendering
takes seconds when the machine is loaded."""
_HIDE_NOTIFICATIONS = (
    "(() => { const s = document.createElement('style');"
    " s.textContent = '.mantine-Notifications-root { display: none !important; }';"
    " document.head.appendChild(s); return true; })()"
)


def find_chromium() -> str | None:
    """Path of a Chromium executable (``$K2P_CHROMIUM`` first), or None."""
    env = os.environ.get("K2P_CHROMIUM")
    if env:
        return env
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


class HeadlessChromium:
    """``with HeadlessChromium() as browser: browser.open(url); image = browser.screenshot()``.

    ``screenshot`` returns an (H, W, 3) uint8 array of the page at ``width`` × ``height`` CSS
    pixels (device scale 1).
    """

    def __init__(self, width: int = 1280, height: int = 720, executable: str | None = None) -> None:
        self.width, self.height = width, height
        found = executable or find_chromium()
        if found is None:
            raise K2PError("no Chromium found (install Debian's chromium, or set K2P_CHROMIUM)")
        self.executable: str = found
        self._proc: subprocess.Popen | None = None
        self._profile: str | None = None
        self._loop = asyncio.new_event_loop()
        self._ws: Any = None  # the DevTools websocket (a websockets ClientConnection) once open
        self._id = 0

    def __enter__(self) -> HeadlessChromium:
        self._profile = tempfile.mkdtemp(prefix="k2p-chromium-")
        port = free_port()
        self._proc = subprocess.Popen(
            [
                self.executable,
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--disable-default-apps",
                "--disable-extensions",
                "--mute-audio",
                "--disable-dev-shm-usage",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                f"--user-data-dir={self._profile}",
                f"--window-size={self.width},{self.height}",
                f"--remote-debugging-port={port}",
                "about:blank",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        try:
            ws_url = self._page_websocket(port)
            self._ws = self._run(websockets.connect(ws_url, max_size=None, open_timeout=10))
            self.call("Page.enable")
            self.call(
                "Emulation.setDeviceMetricsOverride",
                width=self.width,
                height=self.height,
                deviceScaleFactor=1,
                mobile=False,
            )
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, *exc) -> None:
        if self._ws is not None:
            try:
                self._run(self._ws.close())
            except Exception:
                pass
            self._ws = None
        if self._proc is not None:
            self._proc.terminate()
            try:
                self._proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
            self._proc = None
        if self._profile is not None:
            shutil.rmtree(self._profile, ignore_errors=True)
            self._profile = None
        self._loop.close()

    def _page_websocket(self, port: int, timeout_s: float = 20.0) -> str:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self._proc is not None and self._proc.poll() is not None:
                raise K2PError(f"Chromium exited with code {self._proc.returncode} at start")
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json", timeout=1) as r:
                    tabs = json.load(r)
                pages = [t for t in tabs if t.get("type") == "page"]
                if pages:
                    return str(pages[0]["webSocketDebuggerUrl"])
            except OSError:
                pass
            time.sleep(0.1)
        raise K2PError(f"Chromium's DevTools did not answer within {timeout_s:.0f} s")

    def _run(self, coro):
        return self._loop.run_until_complete(coro)

    def call(self, method: str, **params) -> dict:
        """One DevTools command; returns its result (events in between are dropped)."""
        self._id += 1
        request_id = self._id

        async def go() -> dict:
            await self._ws.send(json.dumps({"id": request_id, "method": method, "params": params}))
            while True:
                message = json.loads(await asyncio.wait_for(self._ws.recv(), timeout=CALL_TIMEOUT_S))
                if message.get("id") == request_id:
                    if "error" in message:
                        raise K2PError(f"DevTools {method}: {message['error'].get('message')}")
                    return message.get("result", {})

        return self._run(go())

    def evaluate(self, expression: str):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result.get("result", {}).get("value")

    def open(self, url: str) -> None:
        self.call("Page.navigate", url=url)
        deadline = time.monotonic() + 20
        while self.evaluate("document.readyState") != "complete":
            if time.monotonic() > deadline:
                raise K2PError(f"{url} did not load within 20 s")
            time.sleep(0.1)
        self.evaluate(_HIDE_NOTIFICATIONS)

    def screenshot(self) -> np.ndarray:
        data = self.call("Page.captureScreenshot", format="png")["data"]
        image = iio.imread(io.BytesIO(base64.b64decode(data)), extension=".png")
        return np.ascontiguousarray(image[..., :3])

    def wait_for(
        self, ready: Callable[[np.ndarray], bool], timeout_s: float = 30.0, poll_s: float = 0.25
    ) -> np.ndarray:
        """Screenshots until ``ready(image)``; returns that image (K2PError on timeout)."""
        deadline = time.monotonic() + timeout_s
        while True:
            image = self.screenshot()
            if ready(image):
                return image
            if time.monotonic() > deadline:
                raise K2PError(f"the page did not show what was expected within {timeout_s:.0f} s")
            time.sleep(poll_s)

    def settled(self, timeout_s: float = 60.0, changed_max: float = 0.001, hold_s: float = 1.0) -> np.ndarray:
        """A screenshot that differs from every one of the ``hold_s`` before it in under
        ``changed_max`` of the scene's pixels (the last updates, shadows and shader compiles have
        landed, and an eased camera has stopped: a slow drift passes between two frames but not
        over the hold)."""
        shots: list[np.ndarray] = []
        held = max(1, round(hold_s / 0.25))  # wait_for's poll

        def unchanged(image: np.ndarray) -> bool:
            shots.append(image)
            return len(shots) > held and all(changed_fraction(s, image) < changed_max for s in shots[-held - 1 : -1])

        return self.wait_for(unchanged, timeout_s)


def changed_fraction(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of the scene's pixels that differ by more than a little between two screenshots."""
    d = np.abs(scene_region(a).astype(int) - scene_region(b).astype(int)).sum(axis=-1)
    return float((d > 40).mean())


def color_mask(image: np.ndarray, rgb: tuple[int, int, int], hue_tol_deg: float = 14.0) -> np.ndarray:
    """Pixels drawn in ``rgb`` under lighting: hue within ``hue_tol_deg``, saturated, not dark.

    Shading changes a surface's brightness and, under white light, its saturation, but keeps its
    hue; so this counts a lit red box as red and the green field, white lines and grey GUI not.
    """
    img = np.asarray(image, dtype=float) / 255.0
    hue, sat, val = _hsv(img)
    target_h, target_s, _ = _hsv(np.asarray(rgb, dtype=float).reshape(1, 1, 3) / 255.0)
    dh = np.abs(hue - target_h[0, 0])
    dh = np.minimum(dh, 360.0 - dh)
    return (dh <= hue_tol_deg) & (sat >= 0.45 * target_s[0, 0]) & (val >= 0.25)


def _hsv(img: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    mx, mn = img.max(axis=-1), img.min(axis=-1)
    d = mx - mn
    safe = np.where(d > 0, d, 1.0)
    h = np.where(mx == r, ((g - b) / safe) % 6.0, np.where(mx == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0))
    h = np.where(d > 0, 60.0 * h, 0.0)
    s = np.where(mx > 0, d / np.where(mx > 0, mx, 1.0), 0.0)
    return h, s, mx


def save_png(path: str | Path, image: np.ndarray) -> None:
    from ..fileio import atomic_path

    with atomic_path(path) as tmp:
        iio.imwrite(tmp, np.asarray(image, dtype=np.uint8), extension=".png")


PANEL_PX: int = 420
"""Width of the viewer's control panel at the right of the page (control_width "large" + margin)."""


def scene_region(image: np.ndarray) -> np.ndarray:
    """The 3D canvas part of a screenshot: everything left of the control panel."""
    return image[:, : max(1, image.shape[1] - PANEL_PX)]


def source_pixels(image: np.ndarray, colors: list[tuple[int, int, int]]) -> list[int]:
    """Pixels of each colour in the 3D part of a screenshot (the legend is in the panel)."""
    scene = scene_region(image)
    return [int(color_mask(scene, c).sum()) for c in colors]


def scene_drawn(image: np.ndarray, viewer, min_pixels: int = 150) -> bool:
    """Every source of ``viewer`` shows in the 3D view with at least ``min_pixels`` pixels."""
    return min(source_pixels(image, [lane.color for lane in viewer.lanes])) >= min_pixels
