"""The floor not in the depth: the shiny_floor scenario (test/tooling/scenarios/shiny_floor.yaml) renders a
floor that returns no depth, so the only level planes in the clouds are table tops and a sideboard
0.25-0.43 m below the sensor (mounted 1.15 m over the floor, tilted 5 degrees down).

- ground_initialization in estimate mode with only ~sensor_height says that no floor is visible and
  publishes nothing (a height alone does not fix the plane of a tilted sensor);
- given tf (the bag's base_link -> camera) or ~up_axis, it publishes the prior plane instead, never a
  table's: every plane it publishes is within 0.1 m of the true sensor height;
- with ~keep_alive, the prior gives way to the estimated floor once a floor comes into view;
- the detection module in estimate mode with tf detects the people on the shiny floor where they are.
"""
import bisect
import re
import subprocess
import time

import pytest

from ros_graph_support import require_ros_graph

SENSOR_HEIGHT = 1.15            # shiny_floor.yaml: mount z
NODE = ['rosrun', 'rgbd_people_tracking', 'ground_initialization', '__ns:=/camera', '_mode:=estimate',
        '_wait_for_subscribers:=0', '__name:=ground_initialization']
POSITION_TOLERANCE = 0.15       # m, detection floor point to the ground truth's
MIN_MATCHED_SHARE = 0.85        # of the visible people in the frames the detector processed
MIN_VISIBILITY = 0.5            # ground truth people less visible than this are not required


@pytest.fixture(scope='module')
def scenario():
    require_ros_graph()
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    return rendered_scenario('shiny_floor')


def run_node(tmp_path, scenario, name, parameters, topics):
    """ground_initialization with `parameters` while the bag's `topics` play in a loop; its log."""
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    with RosSession(tmp_path / name) as ros:
        ros.start('player', ['rosbag', 'play', '--loop', '--quiet', str(scenario.bag), '--topics', *topics,
                             '__name:=player'])
        code = ros.run(name, NODE + parameters, timeout=60.0)
        log = (ros.processes.log_dir / f'{name}.log').read_text(errors='replace')
    return code, log


def published_offsets(log):
    """d of every plane the node published (it logs each one it accepts)."""
    return [float(d) for d in re.findall(r'ground plane \[-?[\d.]+ -?[\d.]+ -?[\d.]+ (-?[\d.]+)\]', log)]


def test_with_only_a_sensor_height_no_plane_is_published_and_the_log_says_why(tmp_path, scenario):
    code, log = run_node(tmp_path, scenario, 'height_only', [f'_sensor_height:={SENSOR_HEIGHT}'],
                         ['/camera/depth_registered/points'])
    assert code == 1, log
    assert 'no floor visible' in log and 'no prior plane to fall back on' in log, log
    seen = re.search(r'the largest level plane in view is ([\d.]+) m below the sensor', log)
    assert seen and float(seen.group(1)) < SENSOR_HEIGHT - 0.5, f'the tables are the largest planes:\n{log}'
    assert published_offsets(log) == [], f'a plane was published:\n{log}'


@pytest.mark.parametrize('name,parameters,topics,source', [
    ('prior_from_tf', [], ['/camera/depth_registered/points', '/tf_static'], 'prior from tf (base_link)'),
    ('prior_from_parameters', [f'_sensor_height:={SENSOR_HEIGHT}', '_up_axis:=-y'],
     ['/camera/depth_registered/points'], 'prior from ~sensor_height and ~up_axis'),
])
def test_with_a_prior_plane_the_prior_is_published_never_a_table(tmp_path, scenario, name, parameters, topics,
                                                                 source):
    code, log = run_node(tmp_path, scenario, name, parameters, topics)
    assert code == 0, log
    assert 'no floor visible' in log and f'publishing the {source} instead' in log, log
    offsets = published_offsets(log)
    assert offsets and all(abs(d - SENSOR_HEIGHT) < 0.1 for d in offsets), f'planes at {offsets}:\n{log}'
    assert f'({source})' in log, log


def floor_points_by_stamp(bag_path):
    """{stamp ns: [(x, y) of each detection's floor point in the fixed frame]} from /detector/output."""
    from rgbd_people_tracking_tooling.architecture.recorded_output import DETECTIONS_TOPIC
    from rgbd_people_tracking_tooling.harness.evaluate import make_typestore, open_bag
    store = make_typestore()
    points = {}
    with open_bag(bag_path) as reader:
        for connection, _, raw in reader.messages():
            if connection.topic == DETECTIONS_TOPIC:
                message = store.deserialize_ros1(raw, connection.msgtype)
                assert message.header.frame_id == 'odom'
                stamp = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
                points[stamp] = [(d.bottom.x, d.bottom.y) for d in message.detections]
    return points


def frame_stamps(frames_file):
    """[(stamp ns, frame index)] from NAME.frames.txt, by stamp."""
    stamps = []
    for line in frames_file.read_text().splitlines():
        if line and not line.startswith('#'):
            frame, _, _, stamp = line.split(',')
            seconds, _, fraction = stamp.partition('.')
            stamps.append((int(seconds) * 1_000_000_000 + int(fraction.ljust(9, '0')[:9]), int(frame)))
    return sorted(stamps)


def test_detection_in_estimate_mode_with_tf_finds_the_people_on_the_shiny_floor(tmp_path, scenario):
    from rgbd_people_tracking_tooling.architecture.graph_runs import run_scenario
    from rgbd_people_tracking_tooling.harness.mot_files import read_ground_truth
    result = run_scenario(scenario, tmp_path / 'graph', ['camera'], use_nodelets=False,
                          extra_args={'ground': 'estimate'})
    log = (result.log_dir / 'graph.log').read_text(errors='replace')
    assert 'publishing the prior from tf (base_link) instead' in log, log[-4000:]
    detections = floor_points_by_stamp(result.output_bag)
    stamps = frame_stamps(scenario.frames)
    frame_of = {}
    for stamp in detections:  # the detector stamps its output with the cloud's stamp
        i = bisect.bisect_left(stamps, (stamp - 1_000_000, 0))
        assert i < len(stamps) and abs(stamps[i][0] - stamp) < 1_000_000, f'no frame at stamp {stamp}'
        frame_of[stamp] = stamps[i][1]
    assert len(detections) >= 0.6 * len(stamps), \
        f'the detector processed {len(detections)} of {len(stamps)} frames (waiting for a ground plane?)'
    truth = {}
    for row in read_ground_truth(scenario.ground_truth):
        if row.visibility >= MIN_VISIBILITY:
            truth.setdefault(row.frame, []).append(row)
    required = matched = 0
    errors = []
    for stamp, points in detections.items():
        for person in truth.get(frame_of[stamp], []):
            required += 1
            nearest = min((((x - person.x) ** 2 + (y - person.y) ** 2) ** 0.5 for x, y in points), default=None)
            if nearest is not None:
                errors.append(nearest)
            matched += nearest is not None and nearest <= POSITION_TOLERANCE
    assert required > 0
    share = matched / required
    assert share >= MIN_MATCHED_SHARE, \
        f'{matched} of {required} visible people detected within {POSITION_TOLERANCE} m ({share:.0%}); ' \
        f'nearest-detection errors (m): {sorted(round(e, 2) for e in errors)}'


def wait_for_plane(ros, node, source, timeout):
    """The ~republish answer once the node's plane comes from `source`."""
    deadline = time.monotonic() + timeout
    while True:
        assert node.running(), f'{node.name} exited:\n{node.log_tail()}'
        completed = subprocess.run(['rosservice', 'call', '--wait', '/camera/ground_initialization/republish'],
                                   env=ros.env(), capture_output=True, text=True, timeout=timeout)
        if f'({source})' in completed.stdout:
            return completed.stdout
        assert time.monotonic() < deadline, f'no plane from {source} within {timeout:.0f} s: {completed.stdout}' \
                                            f'{completed.stderr}\n{node.log_tail()}'
        time.sleep(0.5)


def test_with_keep_alive_the_prior_gives_way_to_the_floor_once_it_is_in_view(tmp_path, scenario):
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    matte = rendered_scenario('ci_short')  # the same mount, a floor that returns depth
    with RosSession(tmp_path / 'kept') as ros:
        shiny = ros.start('shiny', ['rosbag', 'play', '--loop', '--quiet', str(scenario.bag), '--topics',
                                    '/camera/depth_registered/points', '/tf_static', '__name:=shiny'])
        node = ros.start('kept', NODE + ['_keep_alive:=true'])
        prior = wait_for_plane(ros, node, 'prior from tf (base_link)', 40.0)
        shiny.stop(timeout=10.0)
        ros.start('matte', ['rosbag', 'play', '--loop', '--quiet', str(matte.bag), '--topics',
                            '/camera/depth_registered/points', '__name:=matte'])
        estimated = wait_for_plane(ros, node, 'estimated', 40.0)
        assert node.running(), 'keep_alive: the node must stay up'
    offsets = [float(re.search(r'\[(?:-?[\d.]+ ){3}(-?[\d.]+)\]', text).group(1)) for text in (prior, estimated)]
    assert all(abs(d - SENSOR_HEIGHT) < 0.1 for d in offsets), f'planes at {offsets}'
