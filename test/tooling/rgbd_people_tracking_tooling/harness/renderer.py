"""Frame-by-frame RGB-D rendering of a scenario (numpy + OpenCV, no ROS).

API (what the bag writer and the follower's closed-loop test use):

    from rgbd_people_tracking_tooling.harness.scenario import load_scenario
    from rgbd_people_tracking_tooling.harness.renderer import ScenarioRenderer

    renderer = ScenarioRenderer(load_scenario('ci_short'))      # or a Scene; depth_resolution='qvga'
    frame = renderer.render(t=1.5, base_pose=(x, y, yaw), sensor='camera')

`t` is seconds since the scenario start, `base_pose` the pose of base_link in `odom` (x, y metres,
yaw radians; default: the scenario's own robot motion at t), `sensor` the sensor namespace (default:
the first). The returned Frame holds
    rgb            uint8 (H, W, 3) BGR, always VGA (640x480, or 480x640 for a portrait sensor)
    depth          float32 (h, w) metres at the depth resolution, NaN where the Kinect has no depth
    people         [PersonTruth(id, box, visibility, floor_point, height, velocity, depth)] for every
                   person whose body projects into the image (beyond gt_max_depth, the depth
                   sensor's range, with visibility 0: the evaluator's "don't care")
    labels         int32 (H, W): what each RGB pixel shows (0 room, a person's id, 1000+k obstacle k)
    rgb_camera, depth_camera   CameraModel (intrinsics) of the two images
    t_odom_optical 4x4 pose of <sensor>_rgb_optical_frame in odom
    clean_depth    float32 (H, W) exact depth before the sensor model, inf where nothing (and on a
                   shiny floor, `room: {floor_depth: false}`, where the floor is seen)
(`ScenarioRenderer(..., noise=False)` returns the exact depth, NaN where nothing, as `depth`.)
`PersonTruth.box` is (left, top, width, height) in RGB pixels with the image spanning [0, W] x [0, H]
(pixel (u, v) is the square [u, u+1) x [v, v+1)): the amodal box of the whole body from the top of
the head to the feet (occluded parts included), clipped to the image. `visibility` is the fraction of
the body's projected pixels, in or out of the image, that are seen (0 when fully hidden but in view).
`floor_point` is the person's floor point (x, y, 0) in odom. Where everyone is, in view or not:
`renderer.scene.people[i].path.state(t)` (x, y, heading, speed) and `.path.velocity(t)`.

How: each primitive is ray-cast only inside its projected screen rectangle and z-buffered; the room
is one slab intersection per pixel with a texture atlas. The room and static obstacles are cached
per sensor and reused while the sensor does not move, so a static robot redraws only the people.
Sensor noise follows kinect.py. The result depends only on (scenario, t, base_pose, sensor).
"""
import math
from dataclasses import dataclass

import numpy as np

from .geometry import DEPTH_DECIMATION, base_pose_transform
from .kinect import kinect_depth
from .primitives import FLOAT
from .scene import AMBIENT, DIFFUSE, TEXEL, Scene, world_to_camera

SILHOUETTE_SAMPLES = 6000   # lattice points aimed at per person when measuring visibility


@dataclass
class PersonTruth:
    id: int
    box: tuple                  # (left, top, width, height) RGB pixels, clipped to the image
    visibility: float           # 0..1
    floor_point: tuple          # (x, y, 0) in odom
    height: float               # top of the head above the floor, metres
    velocity: tuple             # (vx, vy) in odom, m/s
    depth: float                # optical-frame z of the person's centre, metres


@dataclass
class Frame:
    sensor: str
    t: float
    base_pose: tuple
    rgb: np.ndarray
    depth: np.ndarray
    labels: np.ndarray
    people: list
    rgb_camera: object
    depth_camera: object
    t_odom_optical: np.ndarray
    clean_depth: np.ndarray     # VGA depth before the sensor model (inf where nothing)


class _Grid:
    """Ray directions of a camera's pixels: X (W,), Y (H,), squared length R2 (H, W)."""

    def __init__(self, camera):
        self.camera = camera
        self.xs = ((np.arange(camera.width) - camera.cx) / camera.fx).astype(FLOAT)
        self.ys = ((np.arange(camera.height) - camera.cy) / camera.fy).astype(FLOAT)
        self.r2 = (self.xs[None, :] ** 2 + self.ys[:, None] ** 2 + 1.0).astype(FLOAT)


def _pixel_range(lo, hi, size):
    """Pixels whose centres lie in [lo, hi], clipped to [0, size)."""
    start = 0 if lo <= 0 else min(size, int(math.ceil(lo)))
    stop = size if hi >= size - 1 else max(0, int(math.floor(hi)) + 1)
    return start, stop


class _Buffers:
    def __init__(self, height, width):
        self.depth = np.full((height, width), np.inf, dtype=FLOAT)
        self.rgb = np.zeros((height, width, 3), dtype=np.uint8)
        self.labels = np.zeros((height, width), dtype=np.int32)

    def copy(self):
        other = _Buffers.__new__(_Buffers)
        other.depth, other.rgb, other.labels = self.depth.copy(), self.rgb.copy(), self.labels.copy()
        return other


def _shade_colors(shade, color, tone, tone_color):
    intensity = FLOAT(AMBIENT) + FLOAT(DIFFUSE) * np.maximum(shade, FLOAT(0.0))
    colors = intensity[..., None] * np.asarray(color, dtype=FLOAT)
    if tone is not None:
        colors = np.where(tone[..., None], intensity[..., None] * np.asarray(tone_color, dtype=FLOAT), colors)
    return colors


def draw_primitive(primitive, label, buffers, grid, light):
    """Z-buffer one camera-frame primitive into the buffers."""
    camera = grid.camera
    bounds = primitive.pixel_bounds(camera)
    if bounds is None:
        return
    u0, u1 = _pixel_range(bounds[0], bounds[1], camera.width)
    v0, v1 = _pixel_range(bounds[2], bounds[3], camera.height)
    if u0 >= u1 or v0 >= v1:
        return
    X = grid.xs[None, u0:u1]
    Y = grid.ys[v0:v1, None]
    with np.errstate(invalid='ignore', over='ignore'):   # misses carry t = inf, masked below
        t, shade, tone = primitive.intersect(X, Y, grid.r2[v0:v1, u0:u1], light)
        zbuffer = buffers.depth[v0:v1, u0:u1]
        nearer = t < zbuffer
        if not nearer.any():
            return
        colors = _shade_colors(shade, primitive.color, tone, getattr(primitive, 'tone_color', None))
        colors = colors.astype(np.uint8)
    np.copyto(zbuffer, t, where=nearer)
    np.copyto(buffers.labels[v0:v1, u0:u1], label, where=nearer)
    np.copyto(buffers.rgb[v0:v1, u0:u1], colors, where=nearer[..., None])


def draw_room(room, buffers, grid, rotation_cw, origin):
    """Every pixel's ray leaves the room box through one face: the nearest of the three slab exits.
    The camera must be inside the room. One texture gather gives the colour."""
    if not (room.x0 < origin[0] < room.x1 and room.y0 < origin[1] < room.y1 and 0.0 < origin[2] < room.height):
        raise ValueError(f'the camera at ({origin[0]:.2f}, {origin[1]:.2f}, {origin[2]:.2f}) is outside the room '
                         f'(x {room.x0:g}..{room.x1:g}, y {room.y0:g}..{room.y1:g}, z 0..{room.height:g})')
    X, Y = grid.xs[None, :], grid.ys[:, None]
    d = [FLOAT(rotation_cw[k, 0]) * X + FLOAT(rotation_cw[k, 2]) + FLOAT(rotation_cw[k, 1]) * Y
         for k in range(3)]
    exits = []
    with np.errstate(divide='ignore'):
        for axis, (low, high) in enumerate(((room.x0, room.x1), (room.y0, room.y1), (0.0, room.height))):
            ahead = np.where(d[axis] >= 0, FLOAT(high - origin[axis]), FLOAT(low - origin[axis]))
            exits.append(np.abs(ahead / d[axis]))      # inside the box both have the same sign
    tx, ty, tz = exits
    t = np.minimum(np.minimum(tx, ty), tz)
    through_x = tx <= t
    through_z = (tz <= t) & ~through_x
    # faces: 0 floor, 1 ceiling, 2 wall x0, 3 wall x1, 4 wall y0, 5 wall y1
    face = np.where(through_z, (d[2] >= 0).view(np.int8),
                    np.where(through_x, (d[0] >= 0).view(np.int8) + np.int8(2),
                             (d[1] >= 0).view(np.int8) + np.int8(4)))
    px = (FLOAT(origin[0] - room.x0) + t * d[0]) * FLOAT(1.0 / TEXEL)
    py = (FLOAT(origin[1] - room.y0) + t * d[1]) * FLOAT(1.0 / TEXEL)
    pz = (FLOAT(origin[2]) + t * d[2]) * FLOAT(1.0 / TEXEL)
    col = np.where(through_x, py, px).astype(np.int32)          # textures carry a spare texel at
    row = np.where(through_z, py, pz).astype(np.int32)          # their far edges for rounding
    index = (row + room.row_offset[face]) * room.atlas_width + col
    np.clip(index, 0, len(room.atlas) - 1, out=index)
    buffers.rgb[...] = room.atlas[index]
    buffers.depth[...] = t
    buffers.labels[...] = 0
    return face


def _lattice(lo, hi, stride):
    start = math.ceil(lo / stride) * stride
    return np.arange(start, math.floor(hi) + 1, stride)


def person_silhouette(primitives, grid, bounds, stride):
    """Union of the body's hits on the pixel lattice (multiples of `stride`) over the whole, unclipped
    projection: (us, vs, mask)."""
    camera = grid.camera
    us = _lattice(bounds[0], bounds[1], stride)
    vs = _lattice(bounds[2], bounds[3], stride)
    mask = np.zeros((len(vs), len(us)), dtype=bool)
    if not len(us) or not len(vs):
        return us, vs, mask
    xs = ((us - camera.cx) / camera.fx).astype(FLOAT)
    ys = ((vs - camera.cy) / camera.fy).astype(FLOAT)
    for primitive in primitives:
        pb = primitive.pixel_bounds(camera)
        if pb is None:
            continue
        i0, i1 = np.searchsorted(us, pb[0], 'left'), np.searchsorted(us, pb[1], 'right')
        j0, j1 = np.searchsorted(vs, pb[2], 'left'), np.searchsorted(vs, pb[3], 'right')
        if i0 >= i1 or j0 >= j1:
            continue
        X, Y = xs[None, i0:i1], ys[j0:j1, None]
        with np.errstate(invalid='ignore', over='ignore'):
            t, _, _ = primitive.intersect(X, Y, X * X + Y * Y + FLOAT(1.0), np.zeros(3))
        mask[j0:j1, i0:i1] |= np.isfinite(t)
    return us, vs, mask


class ScenarioRenderer:
    def __init__(self, scene, depth_resolution=None, noise=True):
        self.scene = scene if isinstance(scene, Scene) else Scene(scene)
        self.scenario = self.scene.scenario
        self.depth_resolution = depth_resolution or self.scenario.depth_resolution
        if self.depth_resolution not in DEPTH_DECIMATION:
            raise ValueError(f"depth resolution '{self.depth_resolution}' is not one of "
                             f"{', '.join(DEPTH_DECIMATION)}")
        self.decimation = DEPTH_DECIMATION[self.depth_resolution]
        self.noise = noise
        self._grids = {}
        self._static_cache = {}     # sensor name -> (pose key, buffers)

    def _grid(self, sensor):
        if sensor.name not in self._grids:
            self._grids[sensor.name] = _Grid(sensor.camera)
        return self._grids[sensor.name]

    def _static_layer(self, sensor, grid, t_odom_optical, rotation_oc, translation_oc, light):
        key = tuple(np.round(t_odom_optical[:3].ravel(), 9))
        cached = self._static_cache.get(sensor.name)
        if cached is not None and cached[0] == key:
            return cached[1]
        buffers = _Buffers(sensor.camera.height, sensor.camera.width)
        face = draw_room(self.scene.room, buffers, grid, t_odom_optical[:3, :3], t_odom_optical[:3, 3])
        for label, primitives in self.scene.obstacles:
            for primitive in primitives:
                draw_primitive(primitive.transformed(rotation_oc, translation_oc), label, buffers, grid, light)
        # A shiny floor: the pixels where the floor is seen past the obstacles (people may still cover them).
        shiny_floor = None if self.scenario.room.floor_depth else (face == 0) & (buffers.labels == 0)
        self._static_cache[sensor.name] = (key, (buffers, shiny_floor))
        return buffers, shiny_floor

    def frame_rng(self, sensor, t):
        key = int(round(t * 1e6))
        return np.random.default_rng(np.random.SeedSequence([self.scenario.seed, sensor.index, key & 0xFFFFFFFF,
                                                             key >> 32]))

    def render(self, t, base_pose=None, sensor=None):
        scene = self.scene
        sensor = scene.sensors[0] if sensor is None else (
            sensor if not isinstance(sensor, str) else scene.sensor(sensor))
        if base_pose is None:
            base_pose = scene.robot_pose(t)
        base_pose = tuple(float(v) for v in base_pose)
        t_odom_optical = base_pose_transform(*base_pose) @ sensor.t_base_optical
        rotation_oc, translation_oc = world_to_camera(t_odom_optical)
        light = rotation_oc @ scene.light
        grid = self._grid(sensor)
        camera = sensor.camera
        static_buffers, shiny_floor = self._static_layer(sensor, grid, t_odom_optical, rotation_oc, translation_oc,
                                                         light)
        buffers = static_buffers.copy()

        bodies = []
        for person in scene.people:
            primitives, state = person.primitives(t)
            if primitives is None:
                continue
            in_camera = [p.transformed(rotation_oc, translation_oc) for p in primitives]
            bounds = None
            for primitive in in_camera:
                pb = primitive.pixel_bounds(camera)
                if pb is not None:
                    bounds = pb if bounds is None else (min(bounds[0], pb[0]), max(bounds[1], pb[1]),
                                                        min(bounds[2], pb[2]), max(bounds[3], pb[3]))
            if bounds is None or bounds[1] < -0.5 or bounds[0] > camera.width - 0.5 or \
                    bounds[3] < -0.5 or bounds[2] > camera.height - 0.5:
                continue
            for primitive in in_camera:
                draw_primitive(primitive, person.id, buffers, grid, light)
            bodies.append((person, state, primitives, in_camera, bounds))

        people = [truth for truth in (self._person_truth(*body, buffers, grid, rotation_oc, translation_oc, t)
                                      for body in bodies) if truth is not None]
        clean = buffers.depth
        if shiny_floor is not None:
            clean = np.where(shiny_floor & (buffers.labels == 0), np.float32(np.inf), clean).astype(FLOAT)
        if self.noise:
            depth = kinect_depth(clean, self.frame_rng(sensor, t))
        else:
            depth = np.where(np.isfinite(clean), clean, np.float32(np.nan)).astype(np.float32)
        k = self.decimation
        if k > 1:
            depth = np.ascontiguousarray(depth[::k, ::k])
        return Frame(sensor.name, t, base_pose, buffers.rgb, depth, buffers.labels, people, camera,
                     camera.decimated(k), t_odom_optical, clean)

    def _person_truth(self, person, state, primitives, in_camera, bounds, buffers, grid, rotation_oc,
                      translation_oc, t):
        camera = grid.camera
        width, height = camera.width, camera.height
        centre = rotation_oc @ np.array([state.x, state.y, 1.0]) + translation_oc
        if centre[2] <= 0.0:
            return None
        finite = (max(bounds[0], -2.0 * width), min(bounds[1], 3.0 * width),
                  max(bounds[2], -2.0 * height), min(bounds[3], 3.0 * height))
        area = max(finite[1] - finite[0], 1.0) * max(finite[3] - finite[2], 1.0)
        stride = max(1, int(math.sqrt(area / SILHOUETTE_SAMPLES)))
        us, vs, mask = person_silhouette(in_camera, grid, finite, stride)
        inside_u = (us >= 0) & (us < width)
        inside_v = (vs >= 0) & (vs < height)
        if not mask[np.ix_(inside_v, inside_u)].any():
            return None
        total = int(mask.sum())
        seen = buffers.labels[np.ix_(vs[inside_v], us[inside_u])] == person.id
        visibility = float(seen.sum()) / total if total else 0.0
        if centre[2] > self.scenario.gt_max_depth:
            # Out of the depth sensor's range: a detector may still see the front of such a person
            # through the noise, which is neither a hit nor a false alarm.
            visibility = 0.0
        left, right = max(bounds[0] + 0.5, 0.0), min(bounds[1] + 0.5, float(width))
        top, bottom = max(bounds[2] + 0.5, 0.0), min(bounds[3] + 0.5, float(height))
        top_z = max(p.highest_z() for p in primitives)
        velocity = person.path.velocity(t)
        return PersonTruth(person.id, (left, top, right - left, bottom - top), min(visibility, 1.0),
                           (state.x, state.y, 0.0), float(top_z), velocity, float(centre[2]))
