"""`render_scenario`: render a scenario into NAME.bag, NAME.gt.txt and NAME.frames.txt.

    rosrun rgbd_people_tracking render_scenario NAME_OR_YAML --out DIR [--resolution vga|qvga|qqvga]
                                                [--frames N] [--compression bz2] [--no-progress]
    rosrun rgbd_people_tracking render_scenario --list

Frames are rendered every 1/rate seconds; with several sensors, sensor i of n is stamped i/(n*rate)
later than the first, and frame indices count every sensor's RGB images in bag order.
"""
import argparse
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

from .bag_writer import (FRAMES_HEADER, ScenarioBagWriter, frame_index_line, ground_truth_lines)
from .renderer import ScenarioRenderer
from .scenario import ScenarioError, builtin_scenarios, load_scenario
from .geometry import DEPTH_DECIMATION


@dataclass
class RenderStats:
    bag: Path
    ground_truth: Path
    frame_index: Path
    rgb_frames: int
    person_instances: int
    tracks: int
    render_seconds: float
    total_seconds: float

    @property
    def render_fps(self):
        return self.rgb_frames / self.render_seconds if self.render_seconds > 0 else float('inf')


def frame_schedule(scenario):
    """(global 1-based frame index, sensor index, t seconds) in bag order."""
    sensors = len(scenario.sensors)
    for step in range(scenario.frames):
        for index in range(sensors):
            yield step * sensors + index + 1, index, (step + index / sensors) / scenario.rate


def render_scenario(scenario, out_dir, progress=True, compression=None):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    renderer = ScenarioRenderer(scenario)
    scene = renderer.scene
    bag_path = out_dir / f'{scenario.name}.bag'
    gt_path = out_dir / f'{scenario.name}.gt.txt'
    index_path = out_dir / f'{scenario.name}.frames.txt'
    start_ns = int(round(scenario.start_stamp * 1e9))
    starts = {person.id: person.path.start_time for person in scene.people}
    schedule = list(frame_schedule(scenario))
    if progress:
        from tqdm import tqdm
        schedule = tqdm(schedule, desc=f'render {scenario.name}', unit='frame', file=sys.stderr)
    render_seconds, instances, ids = 0.0, 0, set()
    begin = time.perf_counter()
    with ScenarioBagWriter(bag_path, scene.sensors, compression) as bag, \
            open(gt_path, 'w') as gt_file, open(index_path, 'w') as index_file:
        bag.write_static_transforms(start_ns)
        index_file.write(FRAMES_HEADER + '\n')
        for frame_number, sensor_index, t in schedule:
            sensor = scene.sensors[sensor_index]
            tick = time.perf_counter()
            frame = renderer.render(t, sensor=sensor)
            render_seconds += time.perf_counter() - tick
            stamp_ns = start_ns + int(round(t * 1e9))
            ages = {pid: t - start for pid, start in starts.items()}
            bag.write_frame(frame, sensor, frame_number, stamp_ns, ages)
            for line in ground_truth_lines(frame_number, frame.people):
                gt_file.write(line + '\n')
            index_file.write(frame_index_line(frame_number, sensor, stamp_ns) + '\n')
            instances += len(frame.people)
            ids.update(p.id for p in frame.people)
    return RenderStats(bag_path, gt_path, index_path, scenario.frames * len(scenario.sensors), instances,
                       len(ids), render_seconds, time.perf_counter() - begin)


def main(argv=None):
    parser = argparse.ArgumentParser(prog='render_scenario', description=__doc__.split('\n')[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('scenario', nargs='?', help='built-in scenario name or a scenario yaml file')
    parser.add_argument('--out', help='output folder (created if missing)')
    parser.add_argument('--resolution', choices=tuple(DEPTH_DECIMATION), help='depth resolution')
    parser.add_argument('--frames', type=int, help='render only the first N frames per sensor')
    # rosbags' lz4 chunks fail in Debian's `rosbag play` (ROSLZ4_DATA_ERROR), so only bz2 is offered
    parser.add_argument('--compression', choices=('bz2',),
                        help='bz2-compress the bag chunks: about 6x smaller, 5x slower to write')
    parser.add_argument('--no-progress', action='store_true', help='no progress bar')
    parser.add_argument('--list', action='store_true', help='list the built-in scenarios and exit')
    args = parser.parse_args(argv)
    if args.list:
        for name in builtin_scenarios():
            scenario = load_scenario(name)
            print(f'{name:14s} {scenario.frames:4d} frames x {len(scenario.sensors)} sensor(s)  '
                  f'{scenario.description}')
        return 0
    if not args.scenario or not args.out:
        parser.error('a scenario and --out DIR are required (or --list)')
    try:
        scenario = load_scenario(args.scenario)
    except ScenarioError as err:
        print(f'render_scenario: {err}', file=sys.stderr)
        return 2
    if args.frames is not None:
        if args.frames < 1:
            parser.error('--frames must be at least 1')
        scenario = replace(scenario, frames=min(args.frames, scenario.frames))
    if args.resolution:
        scenario = replace(scenario, depth_resolution=args.resolution)
    stats = render_scenario(scenario, args.out, progress=not args.no_progress, compression=args.compression)
    print(f'{stats.bag}: {stats.rgb_frames} RGB frames, depth {scenario.depth_resolution}, '
          f'{stats.person_instances} person instances, {stats.tracks} tracks')
    print(f'{stats.ground_truth}, {stats.frame_index}')
    print(f'rendering {stats.render_seconds:.1f} s ({stats.render_fps:.1f} frames/s), '
          f'total with bag writing {stats.total_seconds:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
