"""The world of a scenario: a textured room, static obstacles, walking people, the robot and its sensors.

Everything here is in the fixed frame `odom` (z up, z = 0 on the floor). Colours are BGR (the images
are bgr8). Textures and per-person details are drawn from the scenario's seed, so a scenario always
builds the same world.
"""
import math
from dataclasses import dataclass

import cv2
import numpy as np

from .body import Appearance, BodyShape, body_primitives
from .geometry import invert_transform, kinect_rgb_camera, mount_transforms, rot_z
from .primitives import Box, Capsule, Cylinder, Ellipsoid
from .trajectory import TimedPath, Waypoint

TEXEL = 0.01                # metres per texel of the room's textures
OBSTACLE_LABEL_BASE = 1000  # label image: 0 room, person ids 1..999, obstacles from here
AMBIENT = 0.50              # Lambert shading: ambient + diffuse * max(0, n . light)
DIFFUSE = 0.55


def bgr(rgb):
    return (float(rgb[2]), float(rgb[1]), float(rgb[0]))


def _noise(rng, shape, sigma_texels):
    field = rng.standard_normal(shape).astype(np.float32)
    field = cv2.GaussianBlur(field, (0, 0), sigma_texels) if sigma_texels > 0 else field
    return field / (field.std() + 1e-9)


def _carpet_texture(rng, shape, color):
    base = np.array(bgr(color), dtype=np.float32)
    blotches = _noise(rng, shape, 12.0) * 7.0
    fibres = _noise(rng, shape, 0.0) * 6.0
    texture = base[None, None, :] + (blotches + fibres)[..., None]
    return np.clip(texture, 0, 255)


def _wall_texture(rng, length, height, color, doors):
    """A painted wall, `length` x `height` metres; rows go up from the floor."""
    cols, rows = int(math.ceil(length / TEXEL)) + 1, int(math.ceil(height / TEXEL)) + 1
    base = np.array(bgr(color), dtype=np.float32)
    texture = base[None, None, :] + (_noise(rng, (rows, cols), 3.0) * 3.0)[..., None]
    texture = np.ascontiguousarray(texture)
    texture[:int(0.10 / TEXEL)] = bgr((85, 80, 75))                      # baseboard
    position = rng.uniform(0.5, 2.5)
    while position < length - 1.5:
        c0 = int(position / TEXEL)
        if rng.random() < doors:
            door = bgr((150, 110, 75))
            cv2.rectangle(texture, (c0 - 4, 0), (c0 + 94, int(2.14 / TEXEL)), bgr((120, 115, 110)), -1)
            cv2.rectangle(texture, (c0, 0), (c0 + 90, int(2.10 / TEXEL)), door, -1)
            cv2.circle(texture, (c0 + 80, int(1.0 / TEXEL)), 3, bgr((200, 200, 190)), -1)
            position += 0.9
        else:
            width, tall = rng.uniform(0.4, 1.0), rng.uniform(0.4, 0.8)
            bottom = rng.uniform(1.1, 1.4)
            poster = tuple(float(v) for v in rng.uniform(60, 220, 3))
            cv2.rectangle(texture, (c0, int(bottom / TEXEL)), (c0 + int(width / TEXEL),
                          int((bottom + tall) / TEXEL)), poster, -1)
            position += width
        position += rng.uniform(1.5, 4.0)
    return np.clip(texture, 0, 255)


def _ceiling_texture(rng, shape):
    texture = np.full(shape + (3,), 215.0, dtype=np.float32)
    texture += (_noise(rng, shape, 2.0) * 2.0)[..., None]
    texture[::60, :] = 170.0                                             # panel grid, 0.6 m
    texture[:, ::60] = 170.0
    texture[(np.arange(shape[0]) // 60) % 4 == 1, :] += 25.0               # light rows
    return np.clip(texture, 0, 255)


class Room:
    """An axis-aligned box [x0, x1] x [y0, y1] x [0, height] seen from inside: floor, four walls,
    ceiling, each with a texture of TEXEL metres per texel. Faces 0 floor, 1 ceiling, 2 wall x0,
    3 wall x1, 4 wall y0, 5 wall y1."""

    def __init__(self, spec, rng, light):
        self.x0, self.x1 = spec.x
        self.y0, self.y1 = spec.y
        self.height = spec.height
        length, width = self.x1 - self.x0, self.y1 - self.y0
        floor_shape = (int(math.ceil(width / TEXEL)) + 1, int(math.ceil(length / TEXEL)) + 1)
        faces = [
            (_carpet_texture(rng, floor_shape, spec.carpet), np.array([0, 0, 1.0])),
            (_ceiling_texture(rng, floor_shape), np.array([0, 0, -1.0])),
            (_wall_texture(rng, width, self.height, spec.wall, 0.3), np.array([1.0, 0, 0])),
            (_wall_texture(rng, width, self.height, spec.wall, 0.3), np.array([-1.0, 0, 0])),
            (_wall_texture(rng, length, self.height, spec.wall, 0.25), np.array([0, 1.0, 0])),
            (_wall_texture(rng, length, self.height, spec.wall, 0.25), np.array([0, -1.0, 0])),
        ]
        # lit textures stacked into one atlas: a pixel's colour is one gather
        atlas_width = max(tex.shape[1] for tex, _ in faces)
        blocks, self.row_offset = [], []
        offset = 0
        for texture, normal in faces:
            intensity = AMBIENT + DIFFUSE * max(0.0, float(normal @ light))
            lit = np.clip(texture * intensity, 0, 255).astype(np.uint8)
            block = np.zeros((lit.shape[0], atlas_width, 3), np.uint8)
            block[:, :lit.shape[1]] = lit
            blocks.append(block)
            self.row_offset.append(offset)
            offset += lit.shape[0]
        self.atlas = np.concatenate(blocks, axis=0).reshape(-1, 3)
        self.atlas_width = atlas_width
        self.row_offset = np.array(self.row_offset, dtype=np.int32)


def _box(center_xy, bottom, size, yaw, color, offset=(0.0, 0.0)):
    rotation = rot_z(yaw)
    local = rotation @ np.array([offset[0], offset[1], 0.0])
    center = np.array([center_xy[0] + local[0], center_xy[1] + local[1], bottom + size[2] / 2.0])
    return Box(center, rotation, np.array(size) / 2.0, color)


def obstacle_primitives(spec, rng):
    """Primitives of one obstacle (fixed frame)."""
    at, yaw = (spec.x, spec.y), spec.yaw
    rotation = rot_z(yaw)

    def point(dx, dy, z):
        local = rotation @ np.array([dx, dy, 0.0])
        return np.array([at[0] + local[0], at[1] + local[1], z])

    kind = spec.type
    if kind in ('box', 'cabinet'):
        color = bgr(spec.color or ((170, 130, 85) if kind == 'box' else (150, 150, 155)))
        parts = [_box(at, 0.0, spec.size, yaw, color)]
        if kind == 'cabinet':   # door split and handles on the front
            sx, sy, sz = spec.size
            parts.append(_box(at, 0.05, (0.012, 0.01, sz - 0.1), yaw, bgr((90, 90, 95)), (sx / 2, 0.0)))
        return parts
    if kind == 'table':
        sx, sy, sz = spec.size
        color = bgr(spec.color or (140, 100, 60))
        parts = [_box(at, sz - 0.04, (sx, sy, 0.04), yaw, color)]
        for dx in (-1, 1):
            for dy in (-1, 1):
                parts.append(Cylinder(point(dx * (sx / 2 - 0.06), dy * (sy / 2 - 0.06), 0.0),
                                      point(dx * (sx / 2 - 0.06), dy * (sy / 2 - 0.06), sz - 0.04),
                                      0.025, bgr((60, 60, 60))))
        return parts
    if kind == 'chair':
        color = bgr(spec.color or (40, 40, 90))
        frame = bgr((50, 50, 50))
        parts = [_box(at, 0.42, (0.46, 0.46, 0.07), yaw, color),
                 _box(at, 0.52, (0.06, 0.44, 0.45), yaw, color, (-0.22, 0.0))]
        parts.append(Cylinder(point(0, 0, 0.08), point(0, 0, 0.42), 0.025, frame))
        for k in range(5):
            angle = 2 * math.pi * k / 5
            tip = (0.28 * math.cos(angle), 0.28 * math.sin(angle))
            parts.append(Capsule(point(0, 0, 0.07), point(tip[0], tip[1], 0.05), 0.02, frame))
            parts.append(Ellipsoid(point(tip[0], tip[1], 0.03), np.eye(3), (0.03, 0.03, 0.03), frame))
        return parts
    if kind == 'whiteboard':
        width, tall = spec.size or (1.8, 1.2)
        bottom = 0.85
        frame = bgr((170, 170, 175))
        parts = [_box(at, bottom, (0.03, width, tall), yaw, bgr(spec.color or (240, 240, 238))),
                 _box(at, bottom - 0.02, (0.045, width + 0.04, 0.02), yaw, frame),
                 _box(at, bottom + tall, (0.045, width + 0.04, 0.02), yaw, frame)]
        for dy in (-1, 1):
            leg = point(0.0, dy * (width / 2 + 0.02), 0.0)
            parts.append(Cylinder(leg, leg + np.array([0, 0, bottom + tall + 0.05]), 0.02, frame))
            parts.append(_box((leg[0], leg[1]), 0.0, (0.5, 0.05, 0.04), yaw, frame))
        # marker scribbles
        for k in range(int(rng.integers(2, 5))):
            dy = rng.uniform(-width / 2 + 0.2, width / 2 - 0.4)
            dz = rng.uniform(bottom + 0.2, bottom + tall - 0.2)
            parts.append(_box((point(0.02, dy + 0.15, 0)[0], point(0.02, dy + 0.15, 0)[1]), dz,
                              (0.005, rng.uniform(0.15, 0.4), 0.015), yaw, bgr((40, 60, 160))))
        return parts
    if kind == 'pole':
        color = bgr(spec.color or (160, 160, 165))
        return [Cylinder(point(0, 0, 0.0), point(0, 0, spec.height), spec.radius, color)]
    if kind == 'coat_rack':
        metal = bgr(spec.color or (60, 50, 45))
        parts = [Cylinder(point(0, 0, 0.0), point(0, 0, 0.03), 0.22, metal),
                 Cylinder(point(0, 0, 0.0), point(0, 0, 1.78), 0.022, metal),
                 Ellipsoid(point(0, 0, 1.80), np.eye(3), (0.04, 0.04, 0.04), metal)]
        coats = spec.coats or [(40, 45, 60), (90, 40, 35)]
        for k, coat in enumerate(coats):
            angle = 2 * math.pi * k / max(len(coats), 1) + 0.4
            direction = np.array([math.cos(angle), math.sin(angle)])
            hang = point(0.17 * direction[0], 0.17 * direction[1], 1.0)
            color = bgr(coat)
            length = rng.uniform(0.85, 1.05)
            parts.append(Ellipsoid(hang + np.array([0, 0, 1.68 - length / 2 - 1.0]), rot_z(yaw + angle),
                                   (0.08, 0.21, length / 2), color))
            parts.append(Capsule(hang + np.array([0, 0, 0.62]), hang + np.array([0, 0, 0.62]) +
                                 0.12 * np.array([-direction[0], -direction[1], 0.0]), 0.07, color))
        return parts
    raise ValueError(f'unknown obstacle type {kind}')


@dataclass
class Person:
    id: int
    shape: BodyShape
    path: TimedPath

    def primitives(self, t):
        """The body at time t (fixed frame), or None when the person is not in the scene."""
        state = self.path.state(t)
        if not state.exists:
            return None, state
        return body_primitives(self.shape, state.walked, state.gait_amplitude, state.x, state.y,
                               state.heading), state


@dataclass
class Sensor:
    name: str
    camera: object              # CameraModel of the RGB image
    t_base_link: np.ndarray     # base_link -> <name>_link
    t_link_optical: np.ndarray  # <name>_link -> <name>_rgb_optical_frame
    index: int

    @property
    def link_frame(self):
        return f'{self.name}_link'

    @property
    def optical_frame(self):
        return f'{self.name}_rgb_optical_frame'

    @property
    def t_base_optical(self):
        return self.t_base_link @ self.t_link_optical


def _timed_path(waypoints, default_speed, **kwargs):
    return TimedPath([Waypoint(w.x, w.y, w.wait, w.speed or default_speed) for w in waypoints], **kwargs)


class Scene:
    """The scenario's world, ready to be rendered at any time t."""

    def __init__(self, scenario):
        self.scenario = scenario
        rng = np.random.default_rng(np.random.SeedSequence([scenario.seed, 7919, 1]))
        light = np.array([-0.35, 0.25, 1.0])
        self.light = light / np.linalg.norm(light)
        self._room = None
        self.obstacles = []             # (label, [primitives])
        for k, spec in enumerate(scenario.obstacles):
            self.obstacles.append((OBSTACLE_LABEL_BASE + k, obstacle_primitives(spec, rng)))
        self.people = []
        for spec in scenario.people:
            look = Appearance(shirt=bgr(spec.shirt), trousers=bgr(spec.trousers), skin=bgr(spec.skin),
                              hair=bgr(spec.hair), shoes=bgr(spec.shoes), long_sleeves=spec.long_sleeves)
            shape = BodyShape(spec.height, spec.build, float(rng.uniform(0, 2 * math.pi)), look)
            path = _timed_path(spec.path, spec.speed, start_time=spec.start_time, curve=spec.curve,
                               vanish=spec.vanish, facing=spec.facing)
            self.people.append(Person(spec.id, shape, path))
        robot = scenario.robot
        self.robot_path = None
        if robot.path:
            self.robot_path = _timed_path(robot.path, robot.speed, start_time=robot.start_time)
        self.sensors = []
        for index, spec in enumerate(scenario.sensors):
            t_base_link, t_link_optical = mount_transforms(*spec.mount, spec.yaw, spec.tilt, spec.roll)
            self.sensors.append(Sensor(spec.name, kinect_rgb_camera(spec.orientation), t_base_link,
                                       t_link_optical, index))

    @property
    def room(self):
        """The textured room, built on first use (its textures take a few tenths of a second)."""
        if self._room is None:
            rng = np.random.default_rng(np.random.SeedSequence([self.scenario.seed, 7919, 0]))
            self._room = Room(self.scenario.room, rng, self.light)
        return self._room

    def robot_pose(self, t):
        """(x, y, yaw) of base_link in odom at time t."""
        if self.robot_path is None:
            return tuple(self.scenario.robot.pose)
        state = self.robot_path.state(t)
        return (state.x, state.y, state.heading)

    def sensor(self, name):
        for sensor in self.sensors:
            if sensor.name == name:
                return sensor
        raise KeyError(f"no sensor '{name}' (sensors: {', '.join(s.name for s in self.sensors)})")


def world_to_camera(t_odom_optical):
    """(rotation, translation) taking fixed-frame points into the optical frame."""
    t_optical_odom = invert_transform(t_odom_optical)
    return t_optical_odom[:3, :3], t_optical_odom[:3, 3]
