"""Render speed on one core: VGA RGB + VGA depth with the Kinect model, no bag writing.

    python -m rgbd_people_tracking_tooling.harness.benchmark [SCENARIO ...] [--frames N]

Prints a markdown table of CPU time per frame (process time, OpenCV limited to one thread; numpy
runs on one core) for each scenario, over evenly spaced frames of the whole sequence.
"""
import argparse
import sys
import time
from dataclasses import replace

import cv2
import numpy as np

from .render import frame_schedule
from .renderer import ScenarioRenderer
from .scenario import builtin_scenarios, load_scenario


def benchmark(name, frames):
    scenario = replace(load_scenario(name), depth_resolution='vga')
    renderer = ScenarioRenderer(scenario)
    schedule = list(frame_schedule(scenario))
    picks = [schedule[i] for i in np.linspace(0, len(schedule) - 1, min(frames, len(schedule))).astype(int)]
    renderer.render(picks[0][2], sensor=renderer.scene.sensors[picks[0][1]])     # warm-up
    start = time.process_time()
    people = 0
    for _, sensor_index, t in picks:
        people += len(renderer.render(t, sensor=renderer.scene.sensors[sensor_index]).people)
    seconds = (time.process_time() - start) / len(picks)
    return seconds, people / len(picks)


def main(argv=None):
    parser = argparse.ArgumentParser(prog='benchmark', description=__doc__.split('\n')[0])
    parser.add_argument('scenarios', nargs='*', help='default: every built-in scenario')
    parser.add_argument('--frames', type=int, default=60, help='frames per scenario (default 60)')
    args = parser.parse_args(argv)
    cv2.setNumThreads(1)
    print('| scenario | ms / VGA frame | frames/s | people in view |')
    print('|---|---|---|---|')
    for name in args.scenarios or builtin_scenarios():
        seconds, people = benchmark(name, args.frames)
        print(f'| {name} | {seconds * 1000:.1f} | {1.0 / seconds:.1f} | {people:.1f} |', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
