"""Shared by the tests that run a ROS graph from pytest (test_multi_host, test_sensor_faults,
test_rviz_screenshot): skip reasons when ROS or the built package is missing, the scenario they
play, and where artefacts go."""
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
THREE_SENSORS_FRAMES = 90  # 3 s: enough for every track to be confirmed, short enough for a test
CAMERAS = ['cam1', 'cam2', 'cam3']


def require_ros_graph():
    """Skip unless roslaunch, rosbag and this package's nodelets are usable (a built, sourced workspace)."""
    for tool in ('roscore', 'roslaunch', 'rosbag'):
        if shutil.which(tool) is None:
            pytest.skip(f'{tool} not on PATH: source the catkin workspace (devel/setup.bash) first')
    found = subprocess.run(['rospack', 'find', 'rgbd_people_tracking'], capture_output=True, text=True)
    if found.returncode != 0:
        pytest.skip('rospack cannot find rgbd_people_tracking: source the workspace (devel/setup.bash)')
    prefixes = [p for p in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep) if p]
    if not any((Path(p) / 'lib' / 'librgbd_people_tracking_nodelets.so').is_file() for p in prefixes):
        pytest.skip('librgbd_people_tracking_nodelets.so is in no CMAKE_PREFIX_PATH lib/: build the workspace')


def three_sensors():
    """The three_sensors scenario, shortened. Its portrait sensors' images are rendered upright
    (480x640, harness/geometry.py) while the detector's `portrait` option rotates images delivered
    sideways, so the graph runs with portrait:=false (the multi_sensor.launch default) on it."""
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    return rendered_scenario('three_sensors', frames=THREE_SENSORS_FRAMES)


def artifacts_dir():
    path = Path(os.environ.get('RGBD_PT_ARTIFACTS') or REPO / 'artifacts')
    path.mkdir(parents=True, exist_ok=True)
    return path
