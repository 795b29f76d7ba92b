"""Scenarios drawn from a seed: scenes nobody tuned the tracker on.

    from rgbd_people_tracking_tooling.harness.scenario_generator import generated_scenario_file, EVALUATION_SEEDS
    path = generated_scenario_file(2003)      # a yaml (same schema as test/tooling/scenarios), rendered like them

Each seed gives a room, a sensor mount (height, tilt), 2-5 people with their own size, build, clothes,
speed and path, and 0-3 pieces of furniture away from the paths, sometimes a robot driving forward.
Paths are of the kinds the built-in scenarios lack: people entering and leaving through the image
border, crossing the view, walking toward the sensor and away, standing, walking past furniture.

Two disjoint seed sets: TUNING_SEEDS may be looked at while changing the detector or the tracker;
EVALUATION_SEEDS are only ever scored (benchmark_accuracy --generated), never tuned on. The same seed
gives the same yaml on every machine (random.Random(seed), no other source of randomness).
"""
import math
import random
from pathlib import Path

import yaml

TUNING_SEEDS = tuple(range(1000, 1010))
EVALUATION_SEEDS = tuple(range(2000, 2010))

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


def generate_scenario(seed):
    """The scenario mapping (test/tooling/scenarios schema) of one seed."""
    rng = random.Random(seed)
    count = rng.randint(2, 5)
    kinds = ('cross', 'enter', 'leave', 'toward', 'wander', 'stand')
    people, paths = [], []
    for index in range(count):
        path = _path(rng, rng.choices(kinds, weights=(3, 2, 2, 2, 2, 1))[0])
        paths.append(path)
        people.append({
            'id': index + 1, 'height': round(rng.uniform(1.55, 1.95), 2), 'build': round(rng.uniform(0.85, 1.2), 2),
            'shirt': rng.choice(SHIRTS), 'trousers': rng.choice(TROUSERS), 'skin': rng.choice(SKINS),
            'hair': rng.choice(HAIRS), 'sleeves': rng.choice(('long', 'short')),
            'speed': round(rng.uniform(0.6, 1.4), 2), 'start_time': round(rng.uniform(0.0, 4.0), 1),
            'path': path})
        if len(path) == 1:
            people[-1]['facing'] = rng.randrange(0, 360, 30)
    obstacles = []
    for _ in range(rng.randint(0, 3)):
        for _attempt in range(50):
            at = _in_view(rng, inside=0.9)
            if _clear_of_paths(at, paths) and all(math.dist(at, o['at']) > 1.2 for o in obstacles):
                obstacles.append(_furniture(rng, rng.choice(FURNITURE), at))
                break
    mount = [0.1, 0.0, round(rng.uniform(0.9, 1.4), 2)]
    drive = round(rng.uniform(1.0, 2.0), 2) if rng.random() < 0.3 else 0.0
    if drive:  # the robot drives forward a little: everything starts that much farther away
        for item in [point for path in paths for point in _waypoints(path)] + [o['at'] for o in obstacles]:
            item[0] = round(item[0] + drive, 2)
    points = [p for path in paths for p in _waypoints(path)]
    half_width = max(abs(p[1]) for p in points) + rng.uniform(0.8, 2.0)
    room = {'x': [-2.0, round(max(p[0] for p in points) + rng.uniform(1.5, 3.5), 2)],
            'y': [round(-half_width, 2), round(half_width, 2)], 'height': round(rng.uniform(2.6, 3.5), 2),
            'carpet': [rng.randint(60, 170) for _ in range(3)], 'wall': [rng.randint(150, 235) for _ in range(3)]}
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
