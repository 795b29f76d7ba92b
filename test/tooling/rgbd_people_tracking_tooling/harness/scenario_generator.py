"""Scenarios drawn from a seed: scenes nobody tuned the tracker on.

    from rgbd_people_tracking_tooling.harness.scenario_generator import generated_scenario_file, EVALUATION_SEEDS
    path = generated_scenario_file(2003)      # a yaml (same schema as test/tooling/scenarios), rendered like them

Each seed gives a room, a sensor mount (height, tilt), 2-5 people with their own size, build, clothes,
speed and path, and 0-3 pieces of furniture away from the paths, sometimes a robot driving forward.
Paths are of the kinds the built-in scenarios lack: people entering and leaving through the image
border, crossing the view, walking toward the sensor and away, standing, walking past furniture.

A second family, close range (issue 13): a robot with its camera on the front (1.0-1.2 m high,
nearly level, so a standing person's head is out of view closer than about 2 m) and people who come
to 0.6-2 m of it: walking up to it and turning away, passing beside it, standing in front of it, two
side by side, and the robot driving off to follow one of them at about 1.3 m.

Each family has two disjoint seed sets: the tuning seeds may be looked at while changing the detector
or the tracker; the evaluation seeds are only ever scored (benchmark_accuracy --generated), never
tuned on. `generate_scenario(seed)` picks the family from the seed. The same seed gives the same yaml
on every machine (random.Random(seed), no other source of randomness).
"""
import math
import random
from pathlib import Path

import yaml

# Seeds 1010-1029 and 2010-2019 were added together, before any of 2010-2019 was scored; 1030-1059
# later, to look for failures rarer than one scene in thirty, 1060-1119 and 1120-1179 later still
# (tuning only, like the rest: each was looked at once added).
TUNING_SEEDS = tuple(range(1000, 1180))
EVALUATION_SEEDS = tuple(range(2000, 2020))
CLOSE_RANGE_TUNING_SEEDS = tuple(range(3000, 3005))
CLOSE_RANGE_EVALUATION_SEEDS = tuple(range(4000, 4005))

HALF_FOV = math.radians(28.5)       # Kinect v1, horizontal
NEAREST, FARTHEST = 2.2, 8.5        # metres ahead of the sensor (closer: the close-range scenarios)
FRAMES, RATE = 300, 30.0
SHIRTS = ('red', 'dark_red', 'orange', 'yellow', 'green', 'olive', 'teal', 'blue', 'light_blue', 'navy',
          'purple', 'pink', 'white', 'black', 'grey', 'beige', 'brown')
TROUSERS = ('denim', 'black', 'khaki', 'dark_grey', 'navy', 'brown', 'beige', 'grey')
SKINS = ('skin_light', 'skin_medium', 'skin_dark')
HAIRS = ('hair_black', 'hair_brown', 'hair_blond', 'hair_grey')
FURNITURE = ('cabinet', 'cabinet', 'box', 'table', 'chair', 'coat_rack', 'pole')
CLEARANCE = 0.9                     # furniture centre to any path, metres


def _in_view(rng, x=None, inside=0.8):
    """A floor point the sensor sees, `inside` (0..1) of the half-width from the centre line."""
    x = rng.uniform(NEAREST, FARTHEST) if x is None else x
    half = x * math.tan(HALF_FOV)
    return [round(x, 2), round(rng.uniform(-inside, inside) * half, 2)]


def _outside_view(rng, x, side):
    """A floor point just beyond the left (side 1) or right (side -1) image border."""
    return [round(x, 2), round(side * (x * math.tan(HALF_FOV) + rng.uniform(0.6, 1.2)), 2)]


def _path(rng, kind):
    side = rng.choice((-1, 1))
    if kind == 'cross':          # from beyond one border to beyond the other
        x = rng.uniform(NEAREST + 0.5, FARTHEST - 1.0)
        return [_outside_view(rng, x, side), _outside_view(rng, x + rng.uniform(-1.0, 1.0), -side)]
    if kind == 'enter':          # in through a border, then somewhere in view
        x = rng.uniform(NEAREST + 0.5, FARTHEST - 1.0)
        return [_outside_view(rng, x, side), _in_view(rng, inside=0.5), _in_view(rng)]
    if kind == 'leave':          # from inside the view out through a border
        x = rng.uniform(NEAREST + 0.5, FARTHEST - 1.0)
        return [_in_view(rng), _in_view(rng, inside=0.5), _outside_view(rng, x, side)]
    if kind == 'toward':         # from far to near, then turning away
        return [_in_view(rng, rng.uniform(FARTHEST - 1.5, FARTHEST), 0.5),
                _in_view(rng, rng.uniform(NEAREST, NEAREST + 1.0), 0.6),
                _in_view(rng, rng.uniform(NEAREST + 1.5, FARTHEST - 1.0), 0.8)]
    if kind == 'stand':          # one spot, facing somewhere
        return [{'at': _in_view(rng, inside=0.7), 'wait': 30.0}]
    return [_in_view(rng) for _ in range(rng.randint(2, 4))]   # 'wander'


def _distance_to_segment(point, a, b):
    (px, py), (ax, ay), (bx, by) = point, a, b
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / length2))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def _waypoints(path):
    return [p['at'] if isinstance(p, dict) else p for p in path]


def _clear_of_paths(point, paths):
    for path in paths:
        points = _waypoints(path)
        segments = list(zip(points, points[1:])) or [(points[0], points[0])]
        if any(_distance_to_segment(point, a, b) < CLEARANCE for a, b in segments):
            return False
    return True


def _furniture(rng, kind, at):
    item = {'type': kind, 'at': at, 'yaw': rng.randrange(0, 180, 15)}
    if kind == 'cabinet':
        item['size'] = [round(rng.uniform(0.4, 1.2), 2), round(rng.uniform(0.35, 0.6), 2),
                        round(rng.uniform(1.2, 2.0), 2)]
        item['color'] = rng.choice(('wood', 'light_grey', 'white', 'beige'))
    elif kind == 'box':
        item['size'] = [round(rng.uniform(0.3, 0.7), 2) for _ in range(2)] + [round(rng.uniform(0.3, 0.9), 2)]
        item['color'] = 'cardboard'
    elif kind == 'table':
        item['size'] = [round(rng.uniform(0.8, 1.6), 2), round(rng.uniform(0.6, 0.9), 2), 0.75]
    elif kind == 'coat_rack':
        item['coats'] = rng.sample(SHIRTS, rng.randint(1, 3))
    elif kind == 'pole':
        del item['yaw']
    return item


def _person(rng, person_id, path, speed, start_time):
    """A person walking `path`; `speed` and `start_time` are a value or a (low, high) range to draw from."""
    person = {'id': person_id, 'height': round(rng.uniform(1.55, 1.95), 2),
              'build': round(rng.uniform(0.85, 1.2), 2), 'shirt': rng.choice(SHIRTS),
              'trousers': rng.choice(TROUSERS), 'skin': rng.choice(SKINS), 'hair': rng.choice(HAIRS),
              'sleeves': rng.choice(('long', 'short'))}
    person['speed'] = round(rng.uniform(*speed), 2) if isinstance(speed, tuple) else speed
    person['start_time'] = round(rng.uniform(*start_time), 1) if isinstance(start_time, tuple) else start_time
    person['path'] = path
    return person


def _room(rng, points, x_min):
    half_width = max(abs(p[1]) for p in points) + rng.uniform(0.8, 2.0)
    return {'x': [x_min, round(max(p[0] for p in points) + rng.uniform(1.5, 3.5), 2)],
            'y': [round(-half_width, 2), round(half_width, 2)], 'height': round(rng.uniform(2.6, 3.5), 2),
            'carpet': [rng.randint(60, 170) for _ in range(3)], 'wall': [rng.randint(150, 235) for _ in range(3)]}


def _place_furniture(rng, count, paths, kinds, near, far):
    obstacles = []
    for _ in range(count):
        for _attempt in range(50):
            at = _in_view(rng, rng.uniform(near, far), inside=0.9)
            if _clear_of_paths(at, paths) and all(math.dist(at, o['at']) > 1.2 for o in obstacles):
                obstacles.append(_furniture(rng, rng.choice(kinds), at))
                break
    return obstacles


def generate_scenario(seed):
    """The scenario mapping (test/tooling/scenarios schema) of one seed, of the family the seed is in."""
    if seed in CLOSE_RANGE_TUNING_SEEDS or seed in CLOSE_RANGE_EVALUATION_SEEDS:
        return generate_close_range_scenario(seed)
    rng = random.Random(seed)
    count = rng.randint(2, 5)
    kinds = ('cross', 'enter', 'leave', 'toward', 'wander', 'stand')
    people, paths = [], []
    for index in range(count):
        path = _path(rng, rng.choices(kinds, weights=(3, 2, 2, 2, 2, 1))[0])
        paths.append(path)
        people.append(_person(rng, index + 1, path, (0.6, 1.4), (0.0, 4.0)))
        if len(path) == 1:
            people[-1]['facing'] = rng.randrange(0, 360, 30)
    obstacles = _place_furniture(rng, rng.randint(0, 3), paths, FURNITURE, NEAREST, FARTHEST)
    mount = [0.1, 0.0, round(rng.uniform(0.9, 1.4), 2)]
    drive = round(rng.uniform(1.0, 2.0), 2) if rng.random() < 0.3 else 0.0
    if drive:  # the robot drives forward a little: everything starts that much farther away
        for item in [point for path in paths for point in _waypoints(path)] + [o['at'] for o in obstacles]:
            item[0] = round(item[0] + drive, 2)
    room = _room(rng, [p for path in paths for p in _waypoints(path)], -2.0)
    scenario = {
        'name': f'generated_{seed}',
        'description': f'Generated from seed {seed}: {count} people, {len(obstacles)} piece(s) of furniture'
                       f'{", a robot driving forward" if drive else ""}',
        'seed': seed, 'frames': FRAMES, 'rate': RATE, 'depth_resolution': 'qvga',
        'room': room,
        'sensors': [{'name': 'camera', 'mount': mount, 'tilt': round(rng.uniform(0.0, 10.0), 1)}],
        'obstacles': obstacles, 'people': people,
    }
    scenario['robot'] = {'path': [[0.0, 0.0], [drive, 0.0]], 'speed': round(rng.uniform(0.2, 0.4), 2),
                         'start_time': round(rng.uniform(0.0, 3.0), 1)} if drive else {'pose': [0.0, 0.0, 0.0]}
    return scenario


CLOSE_RANGE_FRAMES, CLOSE_RANGE_RATE = 450, 15.0
CAMERA_AHEAD = 0.15                 # the camera on the front of the base, metres ahead of the robot centre
# A person's centre behind their front: close-range distances are to the front (a Kinect v1 sees
# nothing nearer than about 0.5 m, the voxel filter's min_depth).
BODY_HALF_DEPTH = 0.15
CLOSE_RANGE_KINDS = ('approach', 'beside', 'stand', 'pair')
CLOSE_RANGE_FURNITURE = ('cabinet', 'chair', 'pole', 'coat_rack', 'box')


def _ahead(distance, lateral):
    """A floor point `distance` in front of the (still) camera and `lateral` to its left."""
    return [round(CAMERA_AHEAD + distance, 2), round(lateral, 2)]


def _beyond_border(distance, side, rng):
    """A floor point `distance` in front of the camera, just outside its view on `side` (1 left, -1 right)."""
    return _ahead(distance, side * (distance * math.tan(HALF_FOV) + rng.uniform(0.7, 1.2)))


def _close_range_event(rng, kind, start, first_id):
    """People of one close-range event starting at `start` seconds, and the time the next may start
    (when these have come closest and are turning away)."""
    side = rng.choice((-1, 1))
    speed = round(rng.uniform(0.8, 1.2), 2)
    far = rng.uniform(4.5, 6.0)
    if kind == 'approach':       # walks up until its front is 0.6-1.15 m away, waits, turns away, leaves
        near, back = rng.uniform(0.6, 1.15) + BODY_HALF_DEPTH, rng.uniform(3.0, 4.5)
        wait = round(rng.uniform(1.0, 3.0), 1)
        path = [_ahead(far, rng.uniform(-1.0, 1.0)), {'at': _ahead(near, rng.uniform(-0.25, 0.25)), 'wait': wait},
                _ahead(back, side * rng.uniform(0.6, 1.2)), _beyond_border(back, side, rng)]
        return [_person(rng, first_id, path, speed, start)], start + (far - near) / speed + wait
    if kind == 'beside':         # walks past the camera 0.45-0.8 m to one side and out behind it
        lateral = side * rng.uniform(0.45, 0.8)
        path = [_ahead(far, lateral + side * rng.uniform(-0.3, 0.3)), _ahead(-1.8, lateral)]
        return [_person(rng, first_id, path, speed, start)], start + (far - 1.0) / speed
    if kind == 'stand':          # comes in from the side, stands 0.8-2 m in front, leaves the other way
        distance = rng.uniform(0.8, 2.0)
        wait = round(rng.uniform(3.0, 6.0), 1)
        entry = _beyond_border(distance, side, rng)
        path = [entry, {'at': _ahead(distance, rng.uniform(-0.2, 0.2)), 'wait': wait},
                _beyond_border(distance, -side, rng)]
        return [_person(rng, first_id, path, speed, start)], start + abs(entry[1]) / speed + wait
    # 'pair': two side by side up to 1.2-2 m, a pause, then one to each side
    near, gap = rng.uniform(1.2, 2.0), rng.uniform(0.3, 0.4)
    wait = round(rng.uniform(1.0, 2.5), 1)
    people = [_person(rng, first_id + index, [_ahead(far, s * gap), {'at': _ahead(near, s * gap), 'wait': wait},
                                              _beyond_border(near, s, rng)], speed, start)
              for index, s in enumerate((1, -1))]
    return people, start + (far - near) / speed + wait


def generate_close_range_scenario(seed):
    """A close-range scene (see the module doc): 2-3 events one after the other in front of the still
    robot, and in half of the seeds the robot then following one person who stops 1.2-1.5 m ahead."""
    rng = random.Random(seed)
    duration = CLOSE_RANGE_FRAMES / CLOSE_RANGE_RATE
    people, t = [], round(rng.uniform(0.0, 1.5), 1)
    follow = rng.random() < 0.5
    kinds = rng.sample(CLOSE_RANGE_KINDS, rng.randint(2, 3) if not follow else 2)
    for kind in kinds:
        event, t_next = _close_range_event(rng, kind, t, len(people) + 1)
        people += event
        t = round(t_next + rng.uniform(0.5, 2.0), 1)
    for person in people:
        person['vanish'] = True  # every path ends outside the view
    robot = {'pose': [0.0, 0.0, 0.0]}
    if follow:                   # the target comes in from a side, stops ahead, then walks off followed
        side, distance = rng.choice((-1, 1)), rng.uniform(1.2, 1.5)
        speed, wait = round(rng.uniform(0.5, 0.7), 2), round(rng.uniform(1.0, 2.0), 1)
        lateral = rng.uniform(-0.1, 0.15)
        entry = _ahead(distance, side * rng.uniform(2.0, 3.0))
        leaves = t + abs(entry[1] - lateral) / speed + wait
        drive = round(speed * (duration - leaves + 1.0), 2)
        at = _ahead(distance, lateral)
        target = _person(rng, len(people) + 1, [entry, {'at': at, 'wait': wait}, [round(at[0] + drive, 2), at[1]]],
                         speed, t)
        people.append(target)
        robot = {'path': [{'at': [0.0, 0.0], 'wait': round(leaves, 2)}, [drive, 0.0]], 'speed': speed}
    paths = [p['path'] for p in people]
    obstacles = _place_furniture(rng, rng.randint(0, 2), paths, CLOSE_RANGE_FURNITURE, 1.5, 3.5)
    points = [p for path in paths for p in _waypoints(path)] + [o['at'] for o in obstacles]
    scenario = {
        'name': f'generated_{seed}',
        'description': f'Generated close-range scene from seed {seed}: {len(people)} people 0.6-2 m from a front '
                       f'camera ({", ".join(kinds)}{", then the robot following one" if follow else ""}), '
                       f'{len(obstacles)} piece(s) of furniture',
        'seed': seed, 'frames': CLOSE_RANGE_FRAMES, 'rate': CLOSE_RANGE_RATE, 'depth_resolution': 'qvga',
        'room': _room(rng, points, -3.0),
        'sensors': [{'name': 'camera', 'mount': [CAMERA_AHEAD, 0.0, round(rng.uniform(1.0, 1.2), 2)],
                     'tilt': round(rng.uniform(0.0, 3.0), 1)}],
        'robot': robot, 'obstacles': obstacles, 'people': people,
    }
    return scenario


def generated_scenario_file(seed, directory=None):
    """Write (or rewrite, when it differs) the yaml of `seed` and return its path. The default
    directory is the scenario cache's `generated` folder."""
    from .scenario_cache import cache_dir
    folder = Path(directory) if directory else cache_dir() / 'generated'
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f'generated_{seed}.yaml'
    text = yaml.safe_dump(generate_scenario(seed), sort_keys=False, default_flow_style=None)
    if not path.is_file() or path.read_text() != text:
        from ..atomic_files import write_text_atomically
        write_text_atomically(path, text)
    return path
