"""The MuJoCo world of a scene: compiled once from an MjSpec, posed at run time, rendered with one
reused renderer into RGB-D frames with per-object ground truth."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from sim.appearance import Lighting
from sim.builders import planar_object, robot, room
from sim.builders.person import add_person
from sim.camera import (AUTO_EXPOSURE, AutoExposure, T_world_cvcam, intrinsics, pose_matrix, project,
                        settle_gain, transform)
from sim.errors import SceneError
from sim.frame import Frame, ObjectTruth
from sim.human import Person
from sim.renderer import Renderer
from sim.scene import CameraRelativePose, PlanarObjectConfig, Scene, TablePose, WorldPose
from sim.sensor import SensorProfile, add_rgb_noise, apply_depth_noise, resolve_profile
from sim.sensor import rgb_noise as sensor_rgb_noise

# T_cam_obj of an object squarely facing the camera, upright (COMMON conventions).
FACING_CAMERA = np.diag([1.0, -1.0, -1.0])
# R_world_obj of an object facing the robot (world -x), upright: x = world -y, y = world z, z = world -x.
FACING_ROBOT = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def sensor_of(scene: Scene) -> SensorProfile:
    """The scene camera's sensor profile with the scene's overrides applied."""
    c = scene.camera
    return resolve_profile(c.profile, width_px=c.width_px, height_px=c.height_px, fovy_deg=c.fovy_deg,
                           rgb_noise_sigma=c.rgb_noise_sigma, depth_noise=c.depth_noise,
                           disparity_quantisation=c.disparity_quantisation)


def exposure_of(scene: Scene) -> AutoExposure | None:
    """The scene camera's auto-exposure (its profile's, `sim.camera.AUTO_EXPOSURE`, unless the
    scene's ``camera.auto_exposure`` turns it on or off); None: the fixed nominal exposure."""
    c = scene.camera
    default = AUTO_EXPOSURE.get(c.profile)
    if c.auto_exposure is None:
        return default
    return (default or AutoExposure()) if c.auto_exposure else None


def turn(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """3x3 rotation in the object frame: yaw about its vertical axis y, then pitch about its x.
    Positive yaw moves the right edge away from a viewer in front; positive pitch moves the top
    edge toward it."""
    return Rotation.from_euler("YX", [yaw_deg, pitch_deg], degrees=True).as_matrix()


def configure_visual(spec: mujoco.MjSpec, sensor: SensorProfile) -> None:
    """Offscreen buffer size, multisampling, shadows map size and clipping planes."""
    g = spec.visual.global_
    g.offwidth, g.offheight = max(sensor.width_px, 640), max(sensor.height_px, 480)
    spec.visual.quality.offsamples = 0  # multisampling would blend segmentation ids at edges
    spec.visual.quality.shadowsize = 2048
    spec.stat.extent = 2.0
    spec.visual.map.znear = 0.02 / 2.0  # 2 cm
    spec.visual.map.zfar = 30.0 / 2.0  # 30 m


def build_spec(scene: Scene, sensor: SensorProfile) -> mujoco.MjSpec:
    """The scene's MjSpec: room, lights, table, backdrop, robot with its camera, objects, people."""
    spec = mujoco.MjSpec()
    spec.modelname = "hri_scene"
    spec.compiler.degree = False  # joint ranges in radians
    configure_visual(spec, sensor)
    room.add_floor_and_walls(spec)
    room.add_lights(spec, scene.lights, scene.lighting)
    if scene.table.enabled:
        room.add_table(spec, scene.table)
    if scene.backdrop.enabled:
        room.add_backdrop(spec, scene.backdrop)
    cam = scene.camera
    if scene.robot.enabled:
        robot.add_robot(spec, cam.tilt_deg if cam.mount == "head" else None)
    if cam.mount == "free":
        robot.add_camera(spec.worldbody, cam.position_m, robot.look_at_rotation(cam.position_m, cam.look_at_m))
    for obj in scene.objects:
        planar_object.add_planar_object(spec, obj)
    for person in scene.people:
        add_person(spec, person)
    spec.camera(robot.CAMERA_NAME).fovy = sensor.fovy_deg
    return spec


_NO_PERTURBATION = mujoco.MjvPerturb()


def _draw_tiers() -> tuple[mujoco.MjvOption, list[mujoco.MjvOption]]:
    """The colour pass's visual options (`World._colour_scene`): MuJoCo's default less the groups of
    `sim.builders.room.DRAW_LAST`, then per such group one that adds that group's geoms alone."""
    first = mujoco.MjvOption()
    later = []
    for group in room.DRAW_LAST:
        first.geomgroup[group] = 0
        option = mujoco.MjvOption()
        for groups in (option.geomgroup, option.sitegroup, option.jointgroup, option.tendongroup,
                       option.actuatorgroup, option.flexgroup, option.skingroup):
            groups[:] = 0
        option.geomgroup[group] = 1
        later.append(option)
    return first, later


class World:
    """A compiled scene: pose objects and joints, render frames.

    Parameters: ``scene``; ``extra_builders``: callables ``(spec) -> None`` applied to the MjSpec
    before compiling (e.g. people). Members: ``model``, ``data``, ``K`` (3x3), ``sensor``,
    ``lighting`` (the current `Lighting`, None = the scene's own lights; change with `set_lighting`),
    ``people`` (name -> `sim.human.Person` of each of the scene's people, placed),
    ``exposure`` (the camera's `AutoExposure`, None: fixed), ``exposure_gain`` (the gain of the
    last RGB render, 1.0 = nominal).

    Auto-exposure is physical: the gain scales every light's diffuse, ambient and specular, the
    headlight and the glowing materials before rendering, so highlights clip where they would.
    It is metered once per lighting (`set_lighting`, or `meter_exposure` after any other change
    to the room's looks) on the world's initial state (every person placed as built, arms
    down), like a real camera settling over its first frames; the per-case pose does not move it,
    so a case's frame does not depend on the cases before it. RGB noise grows as sqrt(gain)
    (photon shot noise at a metered output level); depth and segmentation are unaffected.
    """

    def __init__(self, scene: Scene, extra_builders: Iterable[Callable[[mujoco.MjSpec], None]] = ()):
        self.scene = scene
        self.sensor = sensor_of(scene)
        spec = build_spec(scene, self.sensor)
        for builder in extra_builders:
            builder(spec)
        try:
            self.model = spec.compile()
        except ValueError as err:
            where = scene.path or "scene"
            raise SceneError(f"{where}: MuJoCo cannot build the scene: {' '.join(str(err).split())}") from None
        if self.model.ngeom >= 65535:
            raise SceneError(f"{scene.path or 'scene'}: too many geoms ({self.model.ngeom}) for segmentation")
        self.data = mujoco.MjData(self.model)
        self.lighting: Lighting | None = None
        self.exposure = exposure_of(scene)
        self.exposure_gain = 1.0
        self._radiance: dict[str, np.ndarray] | None = None  # the unscaled (gain 1) light levels
        self._metered = False
        self.set_lighting(scene.lighting)
        self.K = intrinsics(self.sensor.width_px, self.sensor.height_px, self.sensor.fovy_deg)
        self._cam_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, robot.CAMERA_NAME)
        self._objects = {o.name: o for o in scene.objects}
        self._body = {o.name: self.model.body(planar_object.body_name(o.name)).id for o in scene.objects}
        # geom id + 1 -> object index + 1 (0: not a planar object), for the whole box and the face only
        self._geom_object = np.zeros(self.model.ngeom + 1, np.int32)
        self._geom_face = np.zeros(self.model.ngeom + 1, np.int32)
        for i, obj in enumerate(scene.objects):
            body = self._body[obj.name]
            self._geom_object[1:][self.model.geom_bodyid == body] = i + 1
            self._geom_face[self.model.geom(planar_object.face_geom_name(obj.name)).id + 1] = i + 1
        if scene.robot.enabled:
            for side in ("left", "right"):
                for joint, value in robot.REST_POSE.items():
                    self.set_joint(f"{side}_{joint}", value)
            lo, hi = np.degrees(robot.HEAD_PAN_RANGE)
            if not lo <= scene.robot.head_pan_deg <= hi:
                raise SceneError(f"{scene.path or 'scene'}: robot.head_pan_deg: must be within [{lo:.0f}, {hi:.0f}], "
                                 f"got {scene.robot.head_pan_deg}")
            self.set_joint("head_pan", math.radians(scene.robot.head_pan_deg))
        self._forward()
        for obj in scene.objects:
            self._place_initial(obj)
        # the scene's people, placed as their configs say (arms down); pose them through these
        self.people = {p.name: Person(self, p.name) for p in scene.people}
        self._renderer = Renderer(self.model, self.sensor.height_px, self.sensor.width_px)
        # Anti-aliased RGB: a second renderer whose offscreen buffer is multisampled (MuJoCo reads
        # vis.quality.offsamples when it makes a context); the first stays exact for depth and ids.
        self._rgb_renderer = None
        if scene.camera.antialias_samples:
            self.model.vis.quality.offsamples = scene.camera.antialias_samples
            self._rgb_renderer = Renderer(self.model, self.sensor.height_px, self.sensor.width_px)
            self.model.vis.quality.offsamples = 0
        self._draw_tiers = _draw_tiers()
        # the metering state: data as built (scene people placed), extra-builder people placed below
        self._initial = (self.data.qpos.copy(), self.data.mocap_pos.copy(), self.data.mocap_quat.copy())
        self._cam_quat = self.model.cam_quat[self._cam_id].copy()  # the camera's aim as built (metering)

    def set_lighting(self, lighting: Lighting | None) -> None:
        """Light the scene with the `lighting` rig, or with the scene's own lights (None); no rebuild."""
        if lighting is not None and not isinstance(lighting, Lighting):
            raise SceneError(f"World.set_lighting: expected a Lighting or None, got {lighting!r}")
        if self._radiance is not None:
            self._scale_radiance(1.0)
        room.apply_lighting(self.model, lighting)
        self.lighting = lighting
        self._radiance = self._radiance_levels()
        self.exposure_gain = 1.0
        self._metered = False

    # -- exposure ---------------------------------------------------------------------------

    def _radiance_levels(self) -> dict[str, np.ndarray]:
        m, h = self.model, self.model.vis.headlight
        return {"light_diffuse": m.light_diffuse.copy(), "light_ambient": m.light_ambient.copy(),
                "light_specular": m.light_specular.copy(), "mat_emission": m.mat_emission.copy(),
                "head_ambient": np.array(h.ambient), "head_diffuse": np.array(h.diffuse),
                "head_specular": np.array(h.specular)}

    def _scale_radiance(self, gain: float) -> None:
        """Every light level and emission at ``gain`` x its unscaled value (scene radiance)."""
        base, m, h = self._radiance, self.model, self.model.vis.headlight
        for name in ("light_diffuse", "light_ambient", "light_specular", "mat_emission"):
            getattr(m, name)[:] = base[name] * gain
        h.ambient, h.diffuse, h.specular = base["head_ambient"] * gain, base["head_diffuse"] * gain, base["head_specular"] * gain
        self.exposure_gain = gain

    def meter_exposure(self) -> float:
        """Settle the auto-exposure gain (`sim.camera.settle_gain`) on the world's initial state
        with the current lighting and return it (1.0 without auto-exposure); `render` calls it
        after a lighting change. The posed state is restored afterwards."""
        self._metered = True
        if self.exposure is None:
            self._scale_radiance(1.0)
            return 1.0
        posed = (self.data.qpos.copy(), self.data.mocap_pos.copy(), self.data.mocap_quat.copy())
        aim = self.model.cam_quat[self._cam_id].copy()
        self.data.qpos[:], self.data.mocap_pos[:], self.data.mocap_quat[:] = self._initial
        self.model.cam_quat[self._cam_id] = self._cam_quat
        for i in range(self.model.nnumeric):
            name = self.model.numeric(i).name
            if name.endswith("/placement"):
                Person(self, name[: -len("/placement")])  # placed as built, arms down
        try:
            gain = settle_gain(self._render_rgb_at, self.exposure)
            self._scale_radiance(gain)
        finally:
            self.data.qpos[:], self.data.mocap_pos[:], self.data.mocap_quat[:] = posed
            self.model.cam_quat[self._cam_id] = aim
            self._forward()
        return gain

    def _render_rgb_at(self, gain: float) -> np.ndarray:
        self._scale_radiance(gain)
        return self._render_rgb()

    def _render_rgb(self) -> np.ndarray:
        self._forward()
        colour = self._rgb_renderer or self._renderer
        self._colour_scene(colour)
        colour.disable_depth_rendering()
        colour.disable_segmentation_rendering()
        return colour.render()

    # -- posing -----------------------------------------------------------------------------

    @property
    def object_names(self) -> list[str]:
        return list(self._objects)

    def _forward(self) -> None:
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)

    def _mocap(self, name: str) -> int:
        if name not in self._objects:
            raise SceneError(f"object: no object named {name!r}; objects: {self.object_names}")
        return int(self.model.body_mocapid[self._body[name]])

    def T_world_cam(self) -> np.ndarray:
        """4x4 pose of the camera (OpenCV convention) in the world, for the current joints."""
        self._forward()
        return T_world_cvcam(self.data.cam_xpos[self._cam_id], self.data.cam_xmat[self._cam_id])

    def aim_camera(self, look_at_m) -> None:
        """Turn a free camera (``mount="free"``) to look at ``look_at_m`` (world, metres; image up ~
        world +z) from where it stands; exposure stays metered with the aim as built. SceneError
        for a head camera."""
        if self.scene.camera.mount != "free":
            raise SceneError("World.aim_camera: only a free camera (mount = 'free') can be aimed")
        R = robot.look_at_rotation(self.model.cam_pos[self._cam_id], look_at_m)
        self.model.cam_quat[self._cam_id] = Rotation.from_matrix(R).as_quat(scalar_first=True)
        self._forward()

    def T_world_obj(self, name: str) -> np.ndarray:
        """4x4 pose of object ``name`` (its face frame) in the world."""
        mocap = self._mocap(name)
        R = Rotation.from_quat(self.data.mocap_quat[mocap], scalar_first=True).as_matrix()
        return pose_matrix(R, self.data.mocap_pos[mocap])

    def set_object_pose(self, name: str, T_world_obj: np.ndarray) -> None:
        """Move object ``name`` so its face frame is at ``T_world_obj`` (4x4, metres)."""
        mocap = self._mocap(name)
        T = np.asarray(T_world_obj, float)
        self.data.mocap_pos[mocap] = T[:3, 3]
        self.data.mocap_quat[mocap] = Rotation.from_matrix(T[:3, :3]).as_quat(scalar_first=True)

    def place_in_front_of_camera(self, name: str, distance_m: float, yaw_deg: float = 0.0, pitch_deg: float = 0.0,
                                 offset_m: tuple[float, float] = (0.0, 0.0)) -> None:
        """Face centre on the optical axis at ``distance_m`` (shifted by ``offset_m`` = (right, down)
        in the camera frame), facing the camera upright, then turned by ``yaw_deg`` about the
        object's vertical axis and ``pitch_deg`` about its horizontal axis (see `turn`)."""
        T_cam_obj = pose_matrix(FACING_CAMERA @ turn(yaw_deg, pitch_deg), [offset_m[0], offset_m[1], distance_m])
        self.set_object_pose(name, self.T_world_cam() @ T_cam_obj)

    def _place_initial(self, obj: PlanarObjectConfig) -> None:
        pose = obj.pose
        if isinstance(pose, CameraRelativePose):
            self.place_in_front_of_camera(obj.name, pose.distance_m, pose.yaw_deg, pose.pitch_deg, pose.offset_m)
        elif isinstance(pose, TablePose):
            table = self.scene.table
            R = FACING_ROBOT @ turn(pose.yaw_deg, pose.pitch_deg)
            bottom_edge = np.array([table.distance_m + pose.depth_m, -pose.lateral_m, table.height_m])
            self.set_object_pose(obj.name, pose_matrix(R, bottom_edge + R @ [0.0, obj.height_m / 2, 0.0]))
        elif isinstance(pose, WorldPose):
            phi, theta, psi = pose.euler_deg
            R = Rotation.from_euler("ZYX", [psi, theta, phi], degrees=True).as_matrix()
            self.set_object_pose(obj.name, pose_matrix(R, pose.position_m))
        else:
            raise SceneError(f"object {obj.name!r}: pose: unsupported pose {pose!r}")

    def set_joint(self, name: str, value_rad: float) -> None:
        """Set hinge/slide joint ``name`` (radians or metres); SceneError outside its range."""
        jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise SceneError(f"joint: no joint named {name!r}")
        if self.model.jnt_limited[jid]:
            lo, hi = self.model.jnt_range[jid]
            if not lo - 1e-9 <= value_rad <= hi + 1e-9:
                raise SceneError(f"joint {name!r}: {value_rad:.4f} is outside its range [{lo:.4f}, {hi:.4f}]")
        self.data.qpos[self.model.jnt_qposadr[jid]] = value_rad

    # -- rendering --------------------------------------------------------------------------

    def render(self, seed: int = 0, noise: bool = True, depth_and_masks: bool = True) -> Frame:
        """Render the head camera: RGB, depth, instance masks and ground truth.

        ``noise``: apply the sensor profile's seeded depth and RGB noise (same seed, same frame);
        False gives the noise-free frame, whose depth is NaN only where nothing was hit. With the
        camera's ``antialias_samples``, RGB comes from the multisampled pass; with auto-exposure,
        at the gain metered for the current lighting (`meter_exposure`).

        ``depth_and_masks=False``: the colour pass only, for a caller that reads nothing but the RGB
        and the geometric ground truth (poses, corners). No segmentation pass is rendered, so the
        frame's ``depth`` is None, its ``masks`` and ``face_masks`` are empty and every object's
        ``visible_fraction`` is NaN; the RGB is the full render's, pixel for pixel, noise included.
        SceneError for ``noise`` on a sensor with depth noise (its RGB noise is drawn after the
        depth noise, from the same generator).
        """
        if not depth_and_masks and noise and self.sensor.depth_noise:
            raise SceneError(f"World.render: depth_and_masks=False with noise on the {self.sensor.name!r} sensor, whose "
                             "RGB noise follows its depth noise; render with noise=False and add the RGB noise")
        if not self._metered:
            self.meter_exposure()
        self._forward()
        r = self._renderer
        colour = self._rgb_renderer or r
        if depth_and_masks:
            r.update_scene(self.data, camera=self._cam_id)
        if colour is not r or not depth_and_masks:
            self._colour_scene(colour)
        T_world_cam = T_world_cvcam(self.data.cam_xpos[self._cam_id], self.data.cam_xmat[self._cam_id])
        T_cam_world = np.linalg.inv(T_world_cam)
        if not depth_and_masks:
            self._start_colour_pass(colour)
            rgb_noise = self._rgb_noise(colour, np.random.default_rng(seed)) if noise else None
            truths = {obj.name: self._truth(obj, T_cam_world, None) for obj in self.scene.objects}
            return Frame(rgb=self._finish_colour_pass(colour, rgb_noise), depth=None, masks={}, K=self.K.copy(),
                         T_world_cam=T_world_cam, objects=truths, profile=self.sensor.name, seed=seed)
        # The segmentation pass first, then the colour pass is only started: the GL driver (llvmpipe
        # here) rasterises it in its own threads while this one converts the segmentation buffers,
        # adds the depth noise, draws the RGB noise and builds the masks (issue 19).
        segmentation = self._segmentation_pass()
        if colour is r:
            self._colour_scene(colour)  # the segmentation pass drew the scene in model order
        self._start_colour_pass(colour)
        geom, depth = self._ids_and_depth(*segmentation)
        depth[geom == 0] = np.nan
        rgb_noise = None
        if noise:
            rng = np.random.default_rng(seed)
            depth = apply_depth_noise(depth, self.K, self.sensor, rng)
            rgb_noise = self._rgb_noise(colour, rng)
        if not self.sensor.has_depth:
            depth = np.full_like(depth, np.nan)
        owner, face = np.take(self._geom_object, geom, mode="clip"), np.take(self._geom_face, geom, mode="clip")
        masks, face_masks, truths = {}, {}, {}
        for i, obj in enumerate(self.scene.objects):
            masks[obj.name] = owner == i + 1
            face_masks[obj.name] = face == i + 1
            truths[obj.name] = self._truth(obj, T_cam_world, int(face_masks[obj.name].sum()))
        rgb = self._finish_colour_pass(colour, rgb_noise)
        return Frame(rgb=rgb, depth=depth, masks=masks, K=self.K.copy(), T_world_cam=T_world_cam, objects=truths,
                     profile=self.sensor.name, seed=seed, face_masks=face_masks)

    def object_truths(self) -> dict[str, ObjectTruth]:
        """Every object's `ObjectTruth` in the current state, as a frame rendered now would carry it
        (visible fractions NaN, as a colour-only render's), without rendering."""
        T_cam_world = np.linalg.inv(self.T_world_cam())
        return {obj.name: self._truth(obj, T_cam_world, None) for obj in self.scene.objects}

    def _rgb_noise(self, colour: mujoco.Renderer, rng: np.random.Generator) -> np.ndarray:
        """The frame's RGB noise (`sim.sensor.rgb_noise`): the sensor's sigma x sqrt(exposure gain)."""
        sigma = self.sensor.rgb_noise_sigma * math.sqrt(self.exposure_gain)
        return sensor_rgb_noise((colour.height, colour.width, 3), sigma, rng)

    def _colour_scene(self, colour: mujoco.Renderer) -> None:
        """Update ``colour``'s scene for a colour pass: every geom of group 0 (and the other
        elements MuJoCo's default visual option shows), then those of each group of
        `sim.builders.room.DRAW_LAST` in turn (`_draw_tiers`)."""
        first, later = self._draw_tiers
        colour.update_scene(self.data, camera=self._cam_id, scene_option=first)
        for option in later:
            mujoco.mjv_addGeoms(self.model, self.data, option, _NO_PERTURBATION, mujoco.mjtCatBit.mjCAT_ALL.value, colour.scene)

    def _start_colour_pass(self, colour: mujoco.Renderer) -> None:
        """Submit the colour pass of ``colour`` (the exact or the anti-aliasing renderer, its scene
        updated) and flush it to the GL driver without waiting; `_finish_colour_pass` reads it."""
        from OpenGL import GL

        colour._gl_context.make_current()
        mujoco.mjr_render(colour._rect, colour.scene, colour._mjr_context)
        GL.glFlush()

    def _finish_colour_pass(self, colour: mujoco.Renderer, noise: np.ndarray | None) -> np.ndarray:
        """(H, W, 3) uint8 RGB of the pass `_start_colour_pass` submitted, top row first, plus ``noise``
        (`sim.sensor.rgb_noise`, None: none). Same pixels as ``colour.render()``."""
        import cv2

        bottom_up = np.empty((colour.height, colour.width, 3), np.uint8)
        colour._gl_context.make_current()
        mujoco.mjr_readPixels(bottom_up, None, colour._rect, colour._mjr_context)
        rgb = cv2.flip(bottom_up, 0)  # EGL images are bottom-up
        return rgb if noise is None else add_rgb_noise(rgb, noise, out=rgb)

    def geom_ids(self) -> np.ndarray:
        """(H, W) int32 MuJoCo geom id + 1 seen at each pixel of the current state (0: nothing),
        e.g. to find a person's parts: ``self.model.geom(i - 1).name`` is ``<person>/<part>``."""
        self._forward()
        self._renderer.update_scene(self.data, camera=self._cam_id)
        return self._segmentation_and_depth()[0]

    def _segmentation_and_depth(self) -> tuple[np.ndarray, np.ndarray]:
        """(H, W) int32 geom id + 1 (0: nothing or not a geom) and (H, W) float32 depth (m) of the
        current scene, from ONE segmentation pass (`_segmentation_pass`, `_ids_and_depth`)."""
        return self._ids_and_depth(*self._segmentation_pass())

    def _segmentation_pass(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Render the segmentation pass of the current scene: its id colours (H, W, 3) uint8, its
        reversed-Z depth buffer (H, W) float32, bottom row first, and the (65536,) int32 look-up
        from id colour to geom id + 1 of the scene's geoms (taken now: the colour pass may then
        update the scene), for `_ids_and_depth`.

        mujoco.Renderer's depth mode and segmentation mode render the identical pass (segment and
        id-colour flags on) and read one buffer each; here the pass is rendered once through the
        same renderer's context and both buffers are read.
        """
        r = self._renderer
        h, w = r.height, r.width
        flags = r.scene.flags.copy()
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        r.scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        colours, buffer = np.empty((h, w, 3), np.uint8), np.empty((h, w), np.float32)
        r._gl_context.make_current()  # the anti-aliasing renderer's context may be current
        try:
            mujoco.mjr_render(r._rect, r.scene, r._mjr_context)
            mujoco.mjr_readPixels(colours, buffer, r._rect, r._mjr_context)
        finally:
            np.copyto(r.scene.flags, flags)
        # id colour = segid + 1 in (r, g, b) bytes, 0 = background
        lut = np.zeros(65536, np.int32)
        for g in r.scene.geoms[: r.scene.ngeom]:
            if g.segid >= 0 and g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lut[g.segid + 1] = g.objid + 1
        return colours, buffer, lut

    def _ids_and_depth(self, colours: np.ndarray, buffer: np.ndarray, lut: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`_segmentation_and_depth` from the buffers of `_segmentation_pass`, with mujoco.Renderer's
        own conversions: reversed-Z depth to metres along the optical axis (in float32, within 1e-6
        relative of its float64) and the id colours to geom ids (through the pass's `lut`)."""
        import cv2

        h, w = buffer.shape
        extent = self.model.stat.extent
        far, near = np.float32(self.model.vis.map.zfar * extent), np.float32(self.model.vis.map.znear * extent)
        c = np.float32(-0.5) * (-(far + near) / (far - near)) - np.float32(0.5)
        d = np.float32(-0.5) * (-(np.float32(2) * far * near) / (far - near))
        depth = cv2.flip(buffer, 0)  # EGL images are bottom-up
        depth += c
        np.divide(d, depth, out=depth)
        # fewer than 65535 geoms, so b == 0: segid is the little-endian uint16 of each pixel's (r, g) bytes
        segid = np.ndarray((h, w), np.dtype("<u2"), colours, strides=(3 * w, 3))[::-1]
        return np.take(lut, segid, mode="wrap"), depth  # every uint16 is in range: "wrap" is "clip" without its bounds pass

    def _truth(self, obj: PlanarObjectConfig, T_cam_world: np.ndarray, visible_px: int | None) -> ObjectTruth:
        """``obj``'s truth; ``visible_px``: its face's visible pixels (None: not rendered, fraction NaN)."""
        T_cam_obj = T_cam_world @ self.T_world_obj(obj.name)
        corners_cam = transform(T_cam_obj, planar_object.face_corners(obj.width_m, obj.height_m))
        corners_px = project(self.K, corners_cam)
        if visible_px is None:
            fraction = math.nan
        elif np.all(corners_cam[:, 2] > 1e-6):
            x, y = corners_px[:, 0], corners_px[:, 1]
            area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
            fraction = min(1.0, visible_px / area) if area > 0 else 0.0
        else:
            fraction = 0.0 if visible_px == 0 else 1.0
        return ObjectTruth(name=obj.name, T_cam_obj=T_cam_obj, corners_px=corners_px, visible_fraction=float(fraction),
                           width_m=obj.width_m, height_m=obj.height_m, texture_path=obj.texture,
                           attributes=dict(obj.attributes))

    def close(self) -> None:
        """Free the renderers' GL resources."""
        self._renderer.close()
        if self._rgb_renderer is not None:
            self._rgb_renderer.close()
