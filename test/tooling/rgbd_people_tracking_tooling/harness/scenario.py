"""Scenario files: the yaml schema, its validation and the built-in scenarios.

A scenario is a yaml mapping (all fields but `people` optional; angles in degrees, lengths in metres,
colours as [r, g, b] 0..255 or a name from COLOR_NAMES, `carpet` being the room's carpet colour):

    name: obstacles            # default: the file name without .yaml
    description: text
    seed: 3                    # sensor noise, textures and body details follow from it
    frames: 750                # RGB frames per sensor
    rate: 30.0                 # Hz
    depth_resolution: vga      # vga | qvga | qqvga (RGB is always VGA)
    start_stamp: 1600000000.0  # ROS time of the first frame, seconds
    gt_max_depth: 9.0          # people farther (optical z) get visibility 0 in the ground truth (don't care)
    room: {x: [-3, 20], y: [-4, 4], height: 3.0, carpet: [110, 100, 92], wall: [200, 196, 185]}
                               # room.floor_depth: false -> a shiny floor: the depth sensor gets no
                               # return from it (NaN depth where the floor is seen, RGB unchanged)
    robot:                     # either a fixed pose or a path walked like a person's
      pose: [0, 0, 0]          # x, y, yaw
      path: [[0, 0], [7.5, 0]] # waypoints (as for people); the robot faces along the path
      speed: 0.3
      start_time: 0.0
    sensors:                   # default: one sensor `camera` at [0.1, 0, 1.15], tilt 5
      - name: camera           # namespace; frames <name>_link and <name>_rgb_optical_frame
        mount: [0.1, 0.0, 1.15]
        yaw: 0.0
        tilt: 5.0              # downwards
        roll: 0.0              # about the forward axis: 90 gives a sideways 640x480 image
        orientation: landscape # or portrait (sensor on its side, images delivered upright 480x640)
    obstacles:
      - {type: box, at: [4, 1], yaw: 20, size: [0.5, 0.4, 0.6], color: [150, 110, 70]}
      - {type: cabinet, at: [x, y], yaw: 0, size: [0.8, 0.45, 1.8]}
      - {type: table, at: [x, y], yaw: 0, size: [1.4, 0.8, 0.75]}
      - {type: chair, at: [x, y], yaw: 90}
      - {type: whiteboard, at: [x, y], yaw: 0, size: [1.8, 1.2]}
      - {type: pole, at: [x, y], radius: 0.08, height: 3.0}
      - {type: coat_rack, at: [x, y], coats: [[60, 60, 70], navy]}
    people:
      - id: 1                  # positive integer, unique, < 1000
        height: 1.78
        build: 1.0             # 0.7 .. 1.4
        shirt: red             # colours of shirt, trousers, skin, hair, shoes
        trousers: [40, 40, 60]
        sleeves: long          # long | short
        speed: 1.1             # default walking speed, m/s
        start_time: 0.0        # the person appears then
        vanish: false          # disappear once the path is done
        curve: false           # spline through the waypoints instead of straight legs
        facing: 90             # heading while standing on a one-point path
        path:
          - [2, 3]
          - {at: [6, 3], wait: 2.0, speed: 0.8}

Every error names the file and the field, e.g. `simple.yaml: people[2].path[1].at: expected [x, y]`.
"""
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .geometry import DEPTH_DECIMATION

COLOR_NAMES = {
    'white': (235, 235, 235), 'black': (25, 25, 28), 'grey': (128, 128, 128), 'gray': (128, 128, 128),
    'light_grey': (180, 180, 180), 'dark_grey': (70, 70, 72), 'red': (180, 35, 40),
    'dark_red': (110, 25, 30), 'orange': (220, 120, 40), 'yellow': (220, 200, 60),
    'green': (50, 130, 60), 'olive': (110, 110, 50), 'teal': (40, 120, 120), 'blue': (40, 70, 170),
    'light_blue': (120, 160, 210), 'navy': (30, 35, 80), 'purple': (100, 50, 120),
    'pink': (220, 140, 160), 'brown': (100, 70, 45), 'beige': (200, 180, 150), 'khaki': (160, 145, 100),
    'denim': (60, 80, 120), 'cardboard': (170, 130, 85), 'wood': (140, 100, 60),
    'skin_light': (230, 190, 165), 'skin_medium': (195, 150, 115), 'skin_dark': (120, 85, 60),
    'hair_black': (25, 22, 20), 'hair_brown': (80, 55, 35), 'hair_blond': (190, 160, 100),
    'hair_grey': (150, 150, 150),
}
DEFAULT_CARPET = (110, 100, 92)
DEFAULT_WALL = (200, 196, 185)
OBSTACLE_TYPES = ('box', 'cabinet', 'table', 'chair', 'whiteboard', 'pole', 'coat_rack')
SENSOR_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')
ROBOT_WALL_MARGIN = 0.5     # metres; the sensors must stay inside the room


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message names the file and the field."""


def scenario_dir():
    """Folder of the built-in scenarios: $RGBD_PT_SCENARIO_DIR, else test/tooling/scenarios beside
    this package in the source tree, else share/rgbd_people_tracking/tooling/scenarios of an
    install built with -DINSTALL_TOOLING=ON."""
    env = os.environ.get('RGBD_PT_SCENARIO_DIR')
    if env:
        return Path(env)
    source_tree = Path(__file__).resolve().parents[2] / 'scenarios'
    if source_tree.is_dir():
        return source_tree
    try:
        import rospkg
        return Path(rospkg.RosPack().get_path('rgbd_people_tracking')) / 'tooling' / 'scenarios'
    except Exception:   # rospkg missing or the package not on ROS_PACKAGE_PATH
        return source_tree


def builtin_scenarios():
    folder = scenario_dir()
    return sorted(p.stem for p in folder.glob('*.yaml')) if folder.is_dir() else []


@dataclass
class SensorSpec:
    name: str = 'camera'
    mount: tuple = (0.1, 0.0, 1.15)
    yaw: float = 0.0            # radians
    tilt: float = math.radians(5.0)
    roll: float = 0.0
    orientation: str = 'landscape'


@dataclass
class WaypointSpec:
    x: float
    y: float
    wait: float = 0.0
    speed: float = None         # None: the walker's default speed


@dataclass
class PersonSpec:
    id: int
    path: list
    height: float = 1.75
    build: float = 1.0
    shirt: tuple = (40, 70, 170)
    trousers: tuple = (60, 80, 120)
    skin: tuple = (195, 150, 115)
    hair: tuple = (80, 55, 35)
    shoes: tuple = (40, 40, 40)
    long_sleeves: bool = True
    speed: float = 1.1
    start_time: float = 0.0
    vanish: bool = False
    curve: bool = False
    facing: float = None


@dataclass
class ObstacleSpec:
    type: str
    x: float
    y: float
    yaw: float = 0.0
    size: tuple = None
    color: tuple = None
    radius: float = 0.08
    height: float = 3.0
    coats: list = field(default_factory=list)


@dataclass
class RobotSpec:
    pose: tuple = (0.0, 0.0, 0.0)
    path: list = None
    speed: float = 0.3
    start_time: float = 0.0


@dataclass
class RoomSpec:
    x: tuple = (-3.0, 20.0)
    y: tuple = (-4.0, 4.0)
    height: float = 3.0
    carpet: tuple = DEFAULT_CARPET
    wall: tuple = DEFAULT_WALL
    floor_depth: bool = True    # False: a shiny floor that returns no depth


@dataclass
class Scenario:
    name: str
    people: list
    description: str = ''
    seed: int = 0
    frames: int = 750
    rate: float = 30.0
    depth_resolution: str = 'vga'
    start_stamp: float = 1600000000.0
    gt_max_depth: float = 9.0
    room: RoomSpec = field(default_factory=RoomSpec)
    robot: RobotSpec = field(default_factory=RobotSpec)
    sensors: list = field(default_factory=lambda: [SensorSpec()])
    obstacles: list = field(default_factory=list)
    source: str = '<memory>'

    @property
    def duration(self):
        return self.frames / self.rate


class _Fields:
    """Reads one yaml mapping, naming the file and field in every error and rejecting unknown keys."""

    def __init__(self, mapping, where, source, known):
        self.source = source
        self.where = where
        if not isinstance(mapping, dict):
            self.fail(f'expected a mapping, got {_describe(mapping)}')
        unknown = sorted(set(map(str, mapping)) - set(known))
        if unknown:
            self.fail(f"unknown field '{unknown[0]}' (known: {', '.join(known)})", unknown[0])
        self.mapping = mapping

    def path(self, key=None):
        if key is None:
            return self.where or '<top level>'
        return f'{self.where}.{key}' if self.where else str(key)

    def fail(self, message, key=None):
        raise ScenarioError(f'{self.source}: {self.path(key)}: {message}')

    def has(self, key):
        return key in self.mapping

    def raw(self, key, default=None):
        return self.mapping.get(key, default)

    def number(self, key, default=None, minimum=None, maximum=None, integer=False, required=False):
        if key not in self.mapping:
            if required:
                self.fail('missing required field', key)
            return default
        value = self.mapping[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                (integer and not isinstance(value, int)) or not math.isfinite(value):
            self.fail(f"expected {'an integer' if integer else 'a number'}, got {_describe(value)}", key)
        if minimum is not None and value < minimum:
            self.fail(f'must be >= {minimum}, got {value}', key)
        if maximum is not None and value > maximum:
            self.fail(f'must be <= {maximum}, got {value}', key)
        return value

    def boolean(self, key, default):
        value = self.mapping.get(key, default)
        if not isinstance(value, bool):
            self.fail(f'expected true or false, got {_describe(value)}', key)
        return value

    def text(self, key, default, choices=None):
        value = self.mapping.get(key, default)
        if not isinstance(value, str):
            self.fail(f'expected a string, got {_describe(value)}', key)
        if choices and value not in choices:
            self.fail(f"expected one of {', '.join(choices)}, got '{value}'", key)
        return value

    def vector(self, key, length, default=None, required=False):
        if key not in self.mapping:
            if required:
                self.fail('missing required field', key)
            return default
        return _vector(self.mapping[key], length, self.source, self.path(key))

    def color(self, key, default, carpet=DEFAULT_CARPET):
        if key not in self.mapping:
            return default
        return _color(self.mapping[key], self.source, self.path(key), carpet)


def _describe(value):
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + '...'


def _vector(value, length, source, where):
    names = {2: '[x, y]', 3: '[x, y, z]'}.get(length, f'a list of {length} numbers')
    if not isinstance(value, (list, tuple)) or len(value) != length or \
            any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) for v in value):
        raise ScenarioError(f'{source}: {where}: expected {names}, got {_describe(value)}')
    return tuple(float(v) for v in value)


def _color(value, source, where, carpet):
    if isinstance(value, str):
        if value == 'carpet':
            return tuple(carpet)
        if value not in COLOR_NAMES:
            raise ScenarioError(f"{source}: {where}: unknown colour '{value}' "
                                f"(use [r, g, b] or one of: carpet, {', '.join(sorted(COLOR_NAMES))})")
        return COLOR_NAMES[value]
    rgb = _vector(value, 3, source, where)
    if any(c < 0 or c > 255 for c in rgb):
        raise ScenarioError(f'{source}: {where}: colour components must be 0..255, got {list(value)}')
    return rgb


def _range(fields, key, default):
    value = fields.vector(key, 2, default)
    if value[0] >= value[1]:
        fields.fail(f'expected [min, max] with min < max, got {list(value)}', key)
    return value


def _parse_path(value, source, where, allow_speed=True):
    if not isinstance(value, list) or not value:
        raise ScenarioError(f'{source}: {where}: expected a non-empty list of waypoints, got {_describe(value)}')
    waypoints = []
    for i, item in enumerate(value):
        here = f'{where}[{i}]'
        if isinstance(item, dict):
            fields = _Fields(item, here, source, ('at', 'wait', 'speed') if allow_speed else ('at', 'wait'))
            x, y = fields.vector('at', 2, required=True)
            wait = fields.number('wait', 0.0, minimum=0.0)
            speed = fields.number('speed', None, minimum=0.05, maximum=3.0)
            waypoints.append(WaypointSpec(x, y, float(wait), speed))
        else:
            x, y = _vector(item, 2, source, here)
            waypoints.append(WaypointSpec(x, y))
    return waypoints


def _parse_person(item, index, source, carpet):
    fields = _Fields(item, f'people[{index}]', source,
                     ('id', 'height', 'build', 'shirt', 'trousers', 'skin', 'hair', 'shoes', 'sleeves',
                      'speed', 'start_time', 'vanish', 'curve', 'facing', 'path'))
    if not fields.has('path'):
        fields.fail('missing required field', 'path')
    facing = fields.number('facing', None)
    return PersonSpec(
        id=fields.number('id', required=True, integer=True, minimum=1, maximum=999),
        path=_parse_path(fields.raw('path'), source, fields.path('path')),
        height=float(fields.number('height', 1.75, minimum=1.0, maximum=2.2)),
        build=float(fields.number('build', 1.0, minimum=0.7, maximum=1.4)),
        shirt=fields.color('shirt', PersonSpec.shirt, carpet),
        trousers=fields.color('trousers', PersonSpec.trousers, carpet),
        skin=fields.color('skin', PersonSpec.skin, carpet),
        hair=fields.color('hair', PersonSpec.hair, carpet),
        shoes=fields.color('shoes', PersonSpec.shoes, carpet),
        long_sleeves=fields.text('sleeves', 'long', ('long', 'short')) == 'long',
        speed=float(fields.number('speed', 1.1, minimum=0.05, maximum=3.0)),
        start_time=float(fields.number('start_time', 0.0, minimum=0.0)),
        vanish=fields.boolean('vanish', False),
        curve=fields.boolean('curve', False),
        facing=None if facing is None else math.radians(facing))


def _parse_obstacle(item, index, source, carpet):
    fields = _Fields(item, f'obstacles[{index}]', source,
                     ('type', 'at', 'yaw', 'size', 'color', 'radius', 'height', 'coats'))
    if not fields.has('type'):
        fields.fail('missing required field', 'type')
    kind = fields.text('type', None, OBSTACLE_TYPES)
    x, y = fields.vector('at', 2, required=True)
    size = None
    if fields.has('size'):
        size = fields.vector('size', 2 if kind == 'whiteboard' else 3)
        if any(v <= 0 for v in size):
            fields.fail(f'sizes must be positive, got {list(size)}', 'size')
    elif kind in ('box', 'cabinet', 'table'):
        fields.fail('missing required field', 'size')
    coats = []
    if fields.has('coats'):
        raw = fields.raw('coats')
        if kind != 'coat_rack' or not isinstance(raw, list):
            fields.fail('coats is a list of colours, for a coat_rack only', 'coats')
        coats = [_color(c, source, f'{fields.path("coats")}[{i}]', carpet) for i, c in enumerate(raw)]
    return ObstacleSpec(
        type=kind, x=x, y=y, yaw=math.radians(fields.number('yaw', 0.0)), size=size,
        color=fields.color('color', None, carpet),
        radius=float(fields.number('radius', 0.08, minimum=0.01, maximum=1.0)),
        height=float(fields.number('height', 3.0, minimum=0.1, maximum=5.0)), coats=coats)


def _parse_sensor(item, index, source):
    fields = _Fields(item, f'sensors[{index}]', source, ('name', 'mount', 'yaw', 'tilt', 'roll',
                                                         'orientation'))
    name = fields.text('name', 'camera')
    if not SENSOR_NAME.match(name):
        fields.fail(f"'{name}' is not a valid ROS name (letters, digits, _)", 'name')
    return SensorSpec(
        name=name, mount=fields.vector('mount', 3, SensorSpec.mount),
        yaw=math.radians(fields.number('yaw', 0.0)),
        tilt=math.radians(fields.number('tilt', 5.0, minimum=-45.0, maximum=60.0)),
        roll=math.radians(fields.number('roll', 0.0, minimum=-180.0, maximum=180.0)),
        orientation=fields.text('orientation', 'landscape', ('landscape', 'portrait')))


def _check_inside(room, waypoints, where, source, margin, single=False):
    for j, point in enumerate(waypoints):
        if not (room.x[0] + margin < point.x < room.x[1] - margin and
                room.y[0] + margin < point.y < room.y[1] - margin):
            field = where if single else f'{where}[{j}]'
            raise ScenarioError(f'{source}: {field}: ({point.x:g}, {point.y:g}) is outside the room '
                                f'(x {room.x[0]:g}..{room.x[1]:g}, y {room.y[0]:g}..{room.y[1]:g}'
                                f'{f", less {margin:g} m from the walls" if margin else ""})')


def parse_scenario(data, source='<memory>', default_name='scenario'):
    """A Scenario from a yaml mapping; raises ScenarioError naming `source` and the field."""
    top = _Fields(data, '', source, ('name', 'description', 'seed', 'frames', 'rate', 'depth_resolution',
                                     'start_stamp', 'gt_max_depth', 'room', 'robot', 'sensors',
                                     'obstacles', 'people'))
    room = RoomSpec()
    if top.has('room'):
        rf = _Fields(top.raw('room'), 'room', source, ('x', 'y', 'height', 'carpet', 'wall', 'floor_depth'))
        room = RoomSpec(x=_range(rf, 'x', RoomSpec.x), y=_range(rf, 'y', RoomSpec.y),
                        height=float(rf.number('height', 3.0, minimum=2.0, maximum=10.0)),
                        carpet=rf.color('carpet', DEFAULT_CARPET), wall=rf.color('wall', DEFAULT_WALL),
                        floor_depth=rf.boolean('floor_depth', True))
    carpet = room.carpet
    robot = RobotSpec()
    if top.has('robot'):
        rb = _Fields(top.raw('robot'), 'robot', source, ('pose', 'path', 'speed', 'start_time'))
        pose = rb.vector('pose', 3, (0.0, 0.0, 0.0))
        path = _parse_path(rb.raw('path'), source, 'robot.path') if rb.has('path') else None
        robot = RobotSpec(pose=(pose[0], pose[1], math.radians(pose[2])), path=path,
                          speed=float(rb.number('speed', 0.3, minimum=0.01, maximum=2.0)),
                          start_time=float(rb.number('start_time', 0.0, minimum=0.0)))
    sensors = [SensorSpec()]
    if top.has('sensors'):
        raw = top.raw('sensors')
        if not isinstance(raw, list) or not raw:
            top.fail(f'expected a non-empty list of sensors, got {_describe(raw)}', 'sensors')
        sensors = [_parse_sensor(item, i, source) for i, item in enumerate(raw)]
        names = [s.name for s in sensors]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise ScenarioError(f"{source}: sensors[{i}].name: '{name}' is used twice")
    obstacles = []
    if top.has('obstacles'):
        raw = top.raw('obstacles')
        if not isinstance(raw, list):
            top.fail(f'expected a list, got {_describe(raw)}', 'obstacles')
        obstacles = [_parse_obstacle(item, i, source, carpet) for i, item in enumerate(raw)]
    if not top.has('people'):
        top.fail('missing required field', 'people')
    raw_people = top.raw('people')
    if not isinstance(raw_people, list):
        top.fail(f'expected a list of people, got {_describe(raw_people)}', 'people')
    people = [_parse_person(item, i, source, carpet) for i, item in enumerate(raw_people)]
    for i, person in enumerate(people):
        _check_inside(room, person.path, f'people[{i}].path', source, 0.0)
    if robot.path:
        _check_inside(room, robot.path, 'robot.path', source, ROBOT_WALL_MARGIN)
    else:
        _check_inside(room, [WaypointSpec(robot.pose[0], robot.pose[1])], 'robot.pose', source,
                      ROBOT_WALL_MARGIN, single=True)
    for i, sensor in enumerate(sensors):
        if max(abs(sensor.mount[0]), abs(sensor.mount[1])) > 1.0 or \
                not 0.1 <= sensor.mount[2] <= room.height - 0.1:
            raise ScenarioError(f'{source}: sensors[{i}].mount: the sensor must sit within 1 m of the '
                                f'robot centre and between 0.1 m and {room.height - 0.1:g} m high, '
                                f'got {list(sensor.mount)}')
    ids = [p.id for p in people]
    for i, pid in enumerate(ids):
        if pid in ids[:i]:
            raise ScenarioError(f'{source}: people[{i}].id: id {pid} is used twice')
    return Scenario(
        name=top.text('name', default_name), description=top.text('description', ''),
        seed=top.number('seed', 0, integer=True, minimum=0),
        frames=top.number('frames', 750, integer=True, minimum=1),
        rate=float(top.number('rate', 30.0, minimum=1.0, maximum=120.0)),
        depth_resolution=top.text('depth_resolution', 'vga', tuple(DEPTH_DECIMATION)),
        start_stamp=float(top.number('start_stamp', 1600000000.0, minimum=1.0)),
        gt_max_depth=float(top.number('gt_max_depth', 9.0, minimum=0.5)),
        room=room, robot=robot, sensors=sensors, obstacles=obstacles, people=people, source=source)


def load_scenario(name_or_path):
    """Load a built-in scenario by name (test/tooling/scenarios/NAME.yaml) or a yaml file by path."""
    text_name = str(name_or_path)
    path = Path(text_name)
    if not (text_name.endswith(('.yaml', '.yml')) or path.exists()):
        candidate = scenario_dir() / f'{text_name}.yaml'
        if not candidate.is_file():
            known = ', '.join(builtin_scenarios()) or 'none found'
            raise ScenarioError(f"{text_name}: no such scenario file or built-in scenario (built-in: {known})")
        path = candidate
    if not path.is_file():
        raise ScenarioError(f'{path}: no such scenario file')
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        mark = getattr(err, 'problem_mark', None)
        where = f'line {mark.line + 1}, column {mark.column + 1}: ' if mark is not None else ''
        problem = getattr(err, 'problem', None) or str(err)
        raise ScenarioError(f'{path}: {where}invalid yaml: {problem}') from None
    return parse_scenario(data, source=str(path), default_name=path.stem)
