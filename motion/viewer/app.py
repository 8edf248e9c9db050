"""KickViewer: the Viser web viewer. Sources side by side (lanes) or overlaid (ghosts), the ball and
its trail, a timeline, per-source protocol numbers, an "evaluate N trials" button and joint plots.

The server owns the state (current step, play/pause, speed, layout, camera preset), so a test
or a script moves the timeline with ``show_step`` and every connected browser follows. One
update draws every source at one step inside ``server.atomic()``: per source, two batched
meshes (the boxes: a unit cube scaled per geom; the spheres: a unit sphere scaled per geom),
one mesh per capsule and per mesh geom (a robot drawn from meshes, the T1), the ball and the
trail. Each source's robot comes in its own scene (robots.py: the Nao's kick world, the T1's).
"""

from __future__ import annotations

import contextlib
import html
import io
import math
import threading
import time
from collections.abc import Sequence

import numpy as np
import viser

from ..errors import ConfigError, K2PError
from ..joints import CYCLE_S
from ..ports import free_port
from ..report import KickReport
from .geometry import (
    BOX,
    CAPSULE,
    MESH,
    SPHERE,
    GeomTrack,
    box_scales_m,
    capsule_mesh,
    field_boxes,
    field_textures,
    geom_mesh,
    robot_shapes,
    sphere_scales_m,
    track_geoms,
    unit_box_mesh,
    unit_sphere_mesh,
)
from .layout import (
    BACKGROUND_RGB,
    GHOST_OPACITY,
    LABEL_LIFT_M,
    LABEL_ROW_M,
    camera_pose,
    check_layout,
    lane_offsets_m,
    source_color,
)
from .plots import kick_window_s, padded_range
from .robots import robot_scene
from .sources import EpisodeStats, ViewerSource

SPEEDS = (0.1, 2.0)
CAMERA_FOV_RAD = math.radians(45.0)
FIELD_TEXTURE_LIFT_M = 0.001
"""A textured field's picture lies this far above its slab (no depth fight)."""
TICK_S = 1.0 / 100.0
"""Playback thread period: twice per 20 ms cycle, so every step shows at 1× (50 updates/s)
and at 2× (100 updates/s) despite clock jitter."""


class _Lane:
    """The scene nodes of one source and its precomputed geom poses."""

    def __init__(self, server: viser.ViserServer, index: int, source: ViewerSource, model_cache: dict) -> None:
        self.source = source
        self.color = source_color(index)
        rollout = source.rollout
        robot = robot_scene(rollout.robot_type)
        if rollout.robot_type not in model_cache:
            model_cache[rollout.robot_type] = robot.build(rollout.robot_type)
        self.model = model = model_cache[rollout.robot_type]
        if rollout.qpos.ndim != 2 or rollout.qpos.shape[1] != model.nq:
            raise K2PError(
                f"source {source.name!r}: qpos has {rollout.qpos.shape[-1]} values per step, the kick world "
                f"of robot {rollout.robot_type!r} has {model.nq}"
            )
        self.shapes = shapes = robot_shapes(model, robot.ball_body, robot.torso_body)
        self.track: GeomTrack = track_geoms(model, shapes, rollout.qpos)
        self.boxes = shapes.of_type(BOX)
        self.spheres = shapes.of_type(SPHERE)
        self.singles = np.concatenate([shapes.of_type(CAPSULE), shapes.of_type(MESH)])
        """Geoms drawn as a mesh node each: capsules and the model's own meshes."""
        scene = server.scene
        self.root = scene.add_frame(f"/sources/{index}", show_axes=False)
        self._scene, self._index = scene, index
        self.step = 0
        self.opacity: float | None = None
        self._add_bodies()
        ball = self.track.ball_pos_world
        segs = np.stack([ball[:-1], ball[1:]], axis=1) if len(ball) > 1 else np.stack([ball, ball], axis=1)
        self._segments = segs.astype(np.float32)
        self.trail = scene.add_line_segments(
            f"/sources/{index}/trail",
            points=self._trail_points(0),
            colors=self.color,
            thickness=3.0,
            thickness_units="screen",
        )
        start = self.track.pos_world[0]
        self._label_base = np.array([start[:, 0].mean(), start[:, 1].mean(), start[:, 2].max() + LABEL_LIFT_M])
        self.label = scene.add_label(
            f"/sources/{index}/label",
            source.name,
            position=self._label_base,
            anchor="bottom-center",
            font_screen_scale=1.3,
        )

    def _add_bodies(self) -> None:
        """The robot's geoms and the ball at the current step, with the current opacity."""
        scene, index, shapes, t, opacity = self._scene, self._index, self.shapes, self.step, self.opacity
        pos, wxyz = self.track.pos_world[t], self.track.wxyz[t]
        box_v, box_f = unit_box_mesh()
        sph_v, sph_f = unit_sphere_mesh()
        dark = tuple(int(c * 0.45) for c in self.color)
        self.box_mesh = scene.add_batched_meshes_simple(
            f"/sources/{index}/boxes",
            box_v,
            box_f,
            batched_wxyzs=wxyz[self.boxes],
            batched_positions=pos[self.boxes],
            batched_scales=box_scales_m(shapes),
            batched_colors=self.color,
            lod="off",
            flat_shading=True,
            opacity=opacity,
        )
        sphere_colors = np.array([dark if shapes.visual[i] else self.color for i in self.spheres], dtype=np.uint8)
        self.sphere_mesh = scene.add_batched_meshes_simple(
            f"/sources/{index}/spheres",
            sph_v,
            sph_f,
            batched_wxyzs=wxyz[self.spheres],
            batched_positions=pos[self.spheres],
            batched_scales=sphere_scales_m(shapes),
            batched_colors=sphere_colors.reshape(-1, 3),
            lod="off",
            opacity=opacity,
        )
        self.single_meshes = []
        for k, i in enumerate(self.singles):
            if shapes.types[i] == CAPSULE:
                v, f = capsule_mesh(shapes.sizes_m[i, 0], shapes.sizes_m[i, 1])
            else:
                v, f = geom_mesh(self.model, int(shapes.robot[i]))
            self.single_meshes.append(
                scene.add_mesh_simple(
                    f"/sources/{index}/geom_{k}",
                    v,
                    f,
                    color=self.color,
                    wxyz=wxyz[i],
                    position=pos[i],
                    opacity=opacity,
                )
            )
        self.ball = scene.add_icosphere(
            f"/sources/{index}/ball",
            radius=shapes.ball_radius_m,
            color=(250, 250, 250),
            subdivisions=2,
            position=self.track.ball_pos_world[t],
            opacity=opacity,
        )

    @property
    def steps(self) -> int:
        return self.track.steps

    def _trail_points(self, t: int) -> np.ndarray:
        """The ball's path up to step t; later segments collapse onto the ball (same array shape)."""
        pts = self._segments.copy()
        pts[t:] = self.track.ball_pos_world[t]
        return pts

    def show(self, t: int) -> None:
        t = min(max(int(t), 0), self.steps - 1)
        if t == self.step:
            return
        pos, wxyz = self.track.pos_world[t], self.track.wxyz[t]
        self.box_mesh.batched_positions = pos[self.boxes]
        self.box_mesh.batched_wxyzs = wxyz[self.boxes]
        self.sphere_mesh.batched_positions = pos[self.spheres]
        self.sphere_mesh.batched_wxyzs = wxyz[self.spheres]
        for mesh, i in zip(self.single_meshes, self.singles, strict=True):
            mesh.position = pos[i]
            mesh.wxyz = wxyz[i]
        self.ball.position = self.track.ball_pos_world[t]
        self.trail.points = self._trail_points(t)
        self.step = t

    def set_offset(self, offset_m: np.ndarray, ghost: bool, label_row: int = 0) -> None:
        """Move the lane to ``offset_m``; overlaid sources stack their labels (row 0 lowest)."""
        self.root.position = (float(offset_m[0]), float(offset_m[1]), float(offset_m[2]))
        self.label.position = self._label_base + np.array([0.0, 0.0, LABEL_ROW_M * label_row])
        opacity = GHOST_OPACITY if ghost else None
        if opacity != self.opacity:
            # viser 1.1.1's client loses a batched mesh whose opacity changes after creation:
            # draw the bodies anew instead.
            for handle in (self.box_mesh, self.sphere_mesh, *self.single_meshes, self.ball):
                handle.remove()
            self.opacity = opacity
            self._add_bodies()


class KickViewer:
    """A running viewer. ``host`` defaults to 127.0.0.1 (local only); ``port`` 0 picks a free one."""

    def __init__(
        self,
        sources: Sequence[ViewerSource],
        *,
        host: str = "127.0.0.1",
        port: int = 8080,
        layout: str = "lanes",
        camera: str = "side",
        joint: str | None = None,
    ) -> None:
        if not sources:
            raise ConfigError("the viewer needs at least one source")
        self.layout = check_layout(layout)
        camera_pose(camera, np.zeros((1, 3)))  # a bad preset fails here, before a server starts
        self.sources = tuple(sources)
        names = _joint_names(self.sources)
        if joint is None:
            joint = robot_scene(self.sources[0].rollout.robot_type).plot_joint
        if joint not in names:
            raise ConfigError(f"joint {joint!r}; valid: {' '.join(names)}")
        if port == 0:
            port = free_port(host)
        with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner; the command prints the URL
            self.server = viser.ViserServer(host=host, port=port, label="k2p view", verbose=False)
        try:
            self.server.scene.set_up_direction("+z")
            self.server.gui.configure_theme(control_width="large", show_share_button=False)
            # the field's green beyond the field, so that no white strip shows above the horizon
            self.server.scene.set_background_image(np.full((4, 4, 3), BACKGROUND_RGB, dtype=np.uint8), format="png")
            self._lock = threading.RLock()
            self._models: dict = {}
            self.colors = [source_color(i) for i in range(len(self.sources))]
            self.steps = max(s.rollout.steps for s in self.sources)
            self.dt_s = float(self.sources[0].rollout.dt_s or CYCLE_S)
            self.step = 0
            self.playing = False
            self.speed = 1.0
            self.camera = camera
            self.updates = 0
            self.labels = True
            self._played_at = 0.0
            # the panel first: a browser that connects gets the numbers before the (larger) scene
            self._gui(joint)
            self._field()
            self.lanes = [_Lane(self.server, i, s, self._models) for i, s in enumerate(self.sources)]
            self.set_layout(layout)
            self.set_camera(camera)
        except BaseException:
            self._stop_server()
            raise
        self.server.on_client_connect(lambda client: self._aim(client))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._playback, name="k2p-view-playback", daemon=True)
        self._thread.start()

    # ---- public control ----------------------------------------------------------------------

    @property
    def host(self) -> str:
        return self.server.get_host()

    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        host = self.host
        if host in ("0.0.0.0", "::", ""):  # every interface: this machine answers as localhost
            host = "localhost"
        shown = f"[{host}]" if ":" in host else host
        return f"http://{shown}:{self.port}/"

    def show_step(self, step: int) -> None:
        """Draw every source at ``step`` (clamped; a shorter rollout holds its last step)."""
        step = min(max(int(step), 0), self.steps - 1)
        with self._lock:
            with self.server.atomic():
                for lane in self.lanes:
                    lane.show(step)
                self.step = step
                if self._slider.value != step:
                    self._slider.value = step
                self._time_md.content = f"t = {step * self.dt_s:.2f} s (step {step} of {self.steps - 1})"
            self.updates += 1

    def play(self) -> None:
        self._played_at = time.perf_counter()  # the playback clock counts from here, not from its last tick
        self.playing = True
        self._play_button.label = "Pause"
        self._play_button.icon = viser.Icon.PLAYER_PAUSE

    def pause(self) -> None:
        self.playing = False
        self._play_button.label = "Play"
        self._play_button.icon = viser.Icon.PLAYER_PLAY

    def set_speed(self, speed: float) -> None:
        if not (SPEEDS[0] - 1e-9 <= speed <= SPEEDS[1] + 1e-9):
            raise ConfigError(f"speed {speed}; valid: {SPEEDS[0]}..{SPEEDS[1]}")
        self.speed = float(speed)
        if abs(self._speed_slider.value - speed) > 1e-9:
            self._speed_slider.value = speed

    def set_layout(self, layout: str) -> None:
        self.layout = check_layout(layout)
        offsets = lane_offsets_m(len(self.lanes), layout)
        with self.server.atomic():
            for i, lane in enumerate(self.lanes):
                overlay = layout == "overlay"
                lane.set_offset(offsets[i], ghost=overlay and i > 0, label_row=i if overlay else 0)
        if self._layout_dropdown.value != layout:
            self._layout_dropdown.value = layout
        self.set_camera(self.camera)

    def show_labels(self, shown: bool) -> None:
        """Show or hide the source names above the robots."""
        self.labels = bool(shown)
        with self.server.atomic():
            for lane in self.lanes:
                lane.label.visible = self.labels
        if self._labels_checkbox.value != self.labels:
            self._labels_checkbox.value = self.labels

    def set_camera(self, preset: str) -> None:
        pos, look = camera_pose(preset, lane_offsets_m(len(self.lanes), self.layout))
        self.camera = preset
        self.server.initial_camera.fov = CAMERA_FOV_RAD
        self.server.initial_camera.position = pos
        self.server.initial_camera.look_at = look
        for client in self.server.get_clients().values():
            self._aim(client)

    def wait(self) -> None:
        """Block until ``stop`` (or Ctrl-C in the caller)."""
        while not self._stop.wait(0.5):
            pass

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        self._stop_server()

    def _stop_server(self) -> None:
        with contextlib.redirect_stdout(io.StringIO()):
            self.server.stop()

    def __enter__(self) -> KickViewer:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    # ---- internals ---------------------------------------------------------------------------

    def _aim(self, client: viser.ClientHandle) -> None:
        pos, look = camera_pose(self.camera, lane_offsets_m(len(self.lanes), self.layout))
        with client.atomic():
            client.camera.up_direction = (0.0, 0.0, 1.0)
            client.camera.fov = CAMERA_FOV_RAD
            client.camera.position = pos
            client.camera.look_at = look

    def _field(self) -> None:
        robot = self.sources[0].rollout.robot_type
        model = robot_scene(robot).build(robot)
        for i, (pos, wxyz, size, rgba) in enumerate(field_boxes(model)):
            color = (int(255 * rgba[0]), int(255 * rgba[1]), int(255 * rgba[2]))
            self.server.scene.add_box(
                f"/field/geom_{i}",
                color=color,
                dimensions=size,
                position=pos,
                wxyz=wxyz,
                cast_shadow=False,
                receive_shadow=0.4 if i == 0 else False,
            )
        for i, (pos, wxyz, size, image) in enumerate(field_textures(model)):
            self.server.scene.add_image(
                f"/field/texture_{i}",
                image,
                float(size[0]),
                float(size[1]),
                format="jpeg",
                position=pos + np.array([0.0, 0.0, FIELD_TEXTURE_LIFT_M]),
                wxyz=wxyz,
                cast_shadow=False,
                receive_shadow=0.4,
            )

    def _playback(self) -> None:
        """Ticks on a fixed schedule (sleeping a fixed time after the work would drift slower)."""
        clock = next_tick = time.perf_counter()
        t_s = 0.0
        while not self._stop.is_set():
            next_tick += TICK_S
            time.sleep(max(0.0, next_tick - time.perf_counter()))
            now = time.perf_counter()
            if now - next_tick > 0.25:  # fell far behind (suspended, overloaded): do not catch up
                next_tick = now
            elapsed, clock = max(0.0, now - max(clock, self._played_at)), now
            if not self.playing:
                t_s = self.step * self.dt_s
                continue
            t_s += elapsed * self.speed
            step = int(t_s / self.dt_s + 1e-9)
            if step >= self.steps:  # loop to the start
                step, t_s = 0, 0.0
            if step != self.step:
                self.show_step(step)

    def _gui(self, joint: str) -> None:
        gui = self.server.gui
        self._stats = gui.add_html(_stats_table(self.sources, self.colors))
        with gui.add_folder("Playback"):
            self._time_md = gui.add_markdown(f"t = 0.00 s (step 0 of {self.steps - 1})")
            self._slider = gui.add_slider("step", min=0, max=max(self.steps - 1, 1), step=1, initial_value=0)
            self._play_button = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            stepper = gui.add_button_group("step by", options=("◀ −1", "+1 ▶"))
            self._speed_slider = gui.add_slider("speed ×", min=SPEEDS[0], max=SPEEDS[1], step=0.1, initial_value=1.0)
            self._layout_dropdown = gui.add_dropdown("layout", options=("lanes", "overlay"), initial_value=self.layout)
            cameras = gui.add_button_group("camera", options=("side", "behind", "top"))
            self._labels_checkbox = gui.add_checkbox("names in the scene", initial_value=True)

        @self._slider.on_update
        def _(_event) -> None:
            if int(self._slider.value) != self.step:
                self.show_step(int(self._slider.value))

        @self._play_button.on_click
        def _(_event) -> None:
            self.pause() if self.playing else self.play()

        @stepper.on_click
        def _(event) -> None:
            self.pause()
            self.show_step(self.step + (1 if event.target.value.startswith("+") else -1))

        @self._speed_slider.on_update
        def _(_event) -> None:
            self.speed = float(self._speed_slider.value)

        @self._layout_dropdown.on_update
        def _(_event) -> None:
            if self._layout_dropdown.value != self.layout:
                self.set_layout(self._layout_dropdown.value)

        @cameras.on_click
        def _(event) -> None:
            self.set_camera(event.target.value)

        @self._labels_checkbox.on_update
        def _(_event) -> None:
            if self._labels_checkbox.value != self.labels:
                self.show_labels(self._labels_checkbox.value)

        with gui.add_folder("Joint plots"):
            self._joint_dropdown = gui.add_dropdown("joint", options=_joint_names(self.sources), initial_value=joint)
        window_s = kick_window_s([s.rollout for s in self.sources])
        self._panels = [
            _SourcePanel(self, source, color, self._joint_dropdown.value, window_s)
            for source, color in zip(self.sources, self.colors, strict=True)
        ]

        @self._joint_dropdown.on_update
        def _(_event) -> None:
            for panel in self._panels:
                panel.plot_joint(self._joint_dropdown.value)


class _SourcePanel:
    """One source's folder: the evaluate button, its report and the joint plot over the kick."""

    def __init__(
        self,
        viewer: KickViewer,
        source: ViewerSource,
        color: tuple[int, int, int],
        joint: str,
        window_s: tuple[float, float],
    ) -> None:
        self.viewer, self.source, self.color = viewer, source, color
        rollout = source.rollout
        t = np.asarray(rollout.time_s, dtype=float)
        self._window = np.flatnonzero((t >= window_s[0] - 1e-9) & (t <= window_s[1] + 1e-9))
        gui = viewer.server.gui
        r, g, b = color
        with gui.add_folder(source.name):
            gui.add_html(f'<div style="height:4px;margin:0 12px;background:rgb({r},{g},{b})"></div>')
            self.report = gui.add_markdown("")
            self.trials = gui.add_number("trials", initial_value=100, min=1, max=10000, step=1)
            self.button = gui.add_button(
                "evaluate N trials",
                icon=viser.Icon.PLAYER_TRACK_NEXT,
                disabled=source.evaluate is None,
                hint=None if source.evaluate else "a recorded rollout cannot be re-run",
            )
            self.progress = gui.add_progress_bar(0.0, visible=False)
            data = self._plot_data(joint)
            self.plot = gui.add_uplot(
                data=data,
                series=self._series(),
                height=180,
                aspect=2.0,
                scales=self._scales(data),
                axes=({"label": "t [s]"}, {"label": "deg"}),
                title=f"{joint} [deg]",
                padding=(16, 16, 0, 0),
            )
        self.button.on_click(lambda _e: self._start_evaluation())

    def _series(self) -> tuple:
        r, g, b = self.color
        return (
            {"label": "t [s]"},
            {"label": "target", "stroke": "rgb(90,90,90)", "width": 1.5, "dash": [6, 4]},
            {"label": "executed", "stroke": f"rgb({r},{g},{b})", "width": 2},
        )

    def _plot_data(self, joint: str) -> tuple[np.ndarray, ...]:
        """Time, target and executed angle [deg] of ``joint`` inside the kick window."""
        rollout, w = self.source.rollout, self._window
        t = np.asarray(rollout.time_s, dtype=float)[w]
        if joint not in rollout.joint_names:
            nan = np.full(len(t), np.nan)
            return (t, nan, nan)
        j = rollout.joint_names.index(joint)
        return (t, np.degrees(rollout.q_target_rad[w, j]), np.degrees(rollout.q_rad[w, j]))

    @staticmethod
    def _scales(data: tuple[np.ndarray, ...]) -> dict:
        low, high = padded_range(data[1:])
        return {"x": {"time": False}, "y": {"auto": False, "range": [low, high]}}

    def plot_joint(self, joint: str) -> None:
        data = self._plot_data(joint)
        self.plot.data = data
        self.plot.scales = self._scales(data)
        self.plot.title = f"{joint} [deg]"

    def _start_evaluation(self) -> None:
        evaluate = self.source.evaluate
        if evaluate is None or self.button.disabled:
            return
        trials = int(self.trials.value)
        self.button.disabled = True
        self.progress.value = 0.0
        self.progress.visible = True
        self.report.content = f"evaluating {trials} trials…"
        done = [0]

        def progress(n: int) -> None:
            done[0] += n
            self.progress.value = 100.0 * done[0] / trials

        def work() -> None:
            try:
                self.report.content = _report_markdown(evaluate(trials, progress))
            except K2PError as exc:
                self.report.content = f"**evaluation failed:** {html.escape(str(exc))}"
            finally:
                self.button.disabled = False
                self.progress.visible = False

        threading.Thread(target=work, name="k2p-view-evaluate", daemon=True).start()


def _joint_names(sources: Sequence[ViewerSource]) -> list[str]:
    """Every joint of any source, in the canonical order of the first one that has it."""
    names: list[str] = []
    for source in sources:
        names += [n for n in source.rollout.joint_names if n not in names]
    return names


def _source_stats(source: ViewerSource) -> EpisodeStats:
    """The protocol's numbers of the shown kick (measured on the recording when it cannot act)."""
    return EpisodeStats.of_trial(source.trial) if source.trial is not None else EpisodeStats.of(source.rollout)


def _stats_table(sources: Sequence[ViewerSource], colors: Sequence[tuple[int, int, int]]) -> str:
    """Every source in one row of the panel's top table: its colour, name and the kick's numbers."""
    cell = "padding:1px 4px;text-align:right;white-space:nowrap"
    head = "".join(f'<th style="{cell}">{h}</th>' for h in ("dist m", "lat m", "height m", "launch m/s", ""))
    rows = []
    for i, (source, (r, g, b)) in enumerate(zip(sources, colors, strict=True)):
        s = _source_stats(source)
        values = (
            f"{s.distance_m:.2f}",
            f"{s.lateral_m:+.2f}",
            f"{s.height_max_m:.2f}",
            f"{s.launch_speed_m_s:.2f}",
            "counted" if s.counted else "not counted",
        )
        rows.append(
            f'<tr id="k2p-row-{i}"><td style="padding:1px 4px"><span id="k2p-swatch-{i}" style="display:inline-block;'
            f'width:14px;height:14px;border-radius:3px;vertical-align:middle;background:rgb({r},{g},{b})"></span></td>'
            f'<td style="padding:1px 4px;overflow-wrap:anywhere">{html.escape(source.name)}</td>'
            + "".join(f'<td style="{cell}">{v}</td>' for v in values)
            + "</tr>"
        )
    note = "protocol trial 0 of each kick (a recording: measured on it); the folders below evaluate N trials"
    return (
        f'<div style="padding:2px 8px;font-size:0.8em"><table id="k2p-stats" style="border-collapse:collapse;'
        f'width:100%"><tr><th></th><th style="padding:1px 4px;text-align:left">source</th>{head}</tr>'
        f'{"".join(rows)}</table><div style="opacity:0.7;margin-top:2px">{note}</div></div>'
    )


def _report_markdown(r: KickReport) -> str:
    return (
        f"**{r.trials} trials, seed {r.seed}**  \n"
        f"accuracy {100 * r.accuracy:.0f} % · distance {r.distance_mean_m:.2f} ± {r.distance_std_m:.2f} m "
        f"(counted {r.distance_counted_mean_m:.2f} ± {r.distance_counted_std_m:.2f} m)  \n"
        f"lateral {r.lateral_mean_m:+.2f} m (|{r.lateral_abs_mean_m:.2f}|) · height {r.height_max_mean_m:.2f} m · "
        f"falls {100 * r.fall_rate:.0f} %"
    )


def update_rate(viewer: KickViewer, updates: int = 300) -> float:
    """Server-side playback speed: full updates (every source at a new step) per second, timed
    over ``updates`` consecutive steps with the playback thread paused."""
    was_playing = viewer.playing
    viewer.pause()
    start_step = viewer.step
    steps = [(start_step + 1 + k) % viewer.steps for k in range(updates)]
    t0 = time.perf_counter()
    for s in steps:
        viewer.show_step(s)
    elapsed = time.perf_counter() - t0
    viewer.show_step(start_step)
    if was_playing:
        viewer.play()
    return updates / elapsed if elapsed > 0 else math.inf
