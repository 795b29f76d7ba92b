"""ground_initialization as a node, on the ci_short scenario's clouds (sensor 1.15 m over the floor,
played in a loop by `rosbag play`):

- with a sensor-height prior that the visible floor contradicts (2.5 m), estimate mode publishes no
  plane and says that no floor is visible, naming the plane it did see;
- with ~keep_alive it stays up after publishing, and its ~reestimate and ~republish services answer
  with the plane (consistent with the prior), so a wrong plane on the topic can be corrected.
"""
import re
import subprocess

import pytest

from ros_graph_support import require_ros_graph

SENSOR_HEIGHT = 1.15  # test/tooling/scenarios/ci_short.yaml: mount z
NODE = ['rosrun', 'rgbd_people_tracking', 'ground_initialization', '__ns:=/camera', '_mode:=estimate']


def plane_offset(text):
    """d of the last `[a b c d]` in text."""
    planes = re.findall(r'\[(-?[\d.]+) (-?[\d.]+) (-?[\d.]+) (-?[\d.]+)\]', text)
    assert planes, text
    return float(planes[-1][3])


@pytest.fixture
def session(tmp_path):
    require_ros_graph()
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    scenario = rendered_scenario('ci_short')
    with RosSession(tmp_path / 'session') as ros:
        ros.start('player', ['rosbag', 'play', '--loop', '--quiet', str(scenario.bag),
                             '--topics', '/camera/depth_registered/points', '__name:=player'])
        yield ros


def log_of(ros, name):
    return (ros.processes.log_dir / f'{name}.log').read_text(errors='replace')


def call(ros, service, timeout=30.0):
    completed = subprocess.run(['rosservice', 'call', '--wait', service], env=ros.env(), capture_output=True, text=True,
                               timeout=timeout)
    assert completed.returncode == 0, completed.stderr
    return completed.stdout


def test_a_floor_contradicting_the_sensor_height_is_refused_with_a_clear_message(session):
    code = session.run('wrong_prior', NODE + ['_sensor_height:=2.5', '_wait_for_subscribers:=0',
                                              '__name:=ground_initialization'], timeout=60.0)
    log = log_of(session, 'wrong_prior')
    assert code == 1, log
    assert 'no floor visible' in log and '2.50 +- 0.50 m below the sensor' in log, log
    seen = re.search(r'the largest level plane in view is ([\d.]+) m below the sensor', log)
    assert seen and abs(float(seen.group(1)) - SENSOR_HEIGHT) < 0.15, log
    assert 'ground plane [' not in log, 'a plane was published anyway'


def test_keep_alive_answers_reestimate_and_republish(session, tmp_path):
    saved = tmp_path / 'ground.yaml'
    node = session.start('kept', NODE + [f'_sensor_height:={SENSOR_HEIGHT}', '_keep_alive:=true',
                                         f'_output_file:={saved}', '__name:=ground_initialization'])
    first = call(session, '/camera/ground_initialization/republish', timeout=60.0)  # --wait: until it is up
    if 'no ground plane yet' in first:  # the service comes up before the first cloud is in
        first = call(session, '/camera/ground_initialization/reestimate', timeout=60.0)
    assert 'success: True' in first, first
    assert abs(plane_offset(first) - SENSOR_HEIGHT) < 0.1, first

    again = call(session, '/camera/ground_initialization/reestimate', timeout=60.0)
    assert 'success: True' in again and 'new ground plane' in again, again
    assert abs(plane_offset(again) - SENSOR_HEIGHT) < 0.1, again
    assert node.running(), 'keep_alive: the node must stay up'
    node.stop(timeout=10.0)  # its log is complete once it has exited
    assert 'agrees with the sensor-height prior' in log_of(session, 'kept')
    assert re.search(r'ground_plane: \[[^\]]+\]', saved.read_text())
