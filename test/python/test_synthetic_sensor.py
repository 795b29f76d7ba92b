"""The synthetic sensor's pieces without a ROS graph: its clock, the truth it publishes, and messages
byte-identical to a rendered bag's (so the closed loop feeds the pipeline what a bag replay does)."""
import io
from dataclasses import replace

import pytest

from rgbd_people_tracking_tooling.harness.lockstep import STAMP_RESOLUTION_NS, LockstepClock, people_states
from rgbd_people_tracking_tooling.harness.scenario import load_scenario, parse_scenario


def test_frame_stamps_are_whole_microseconds_at_the_frame_rate():
    clock = LockstepClock(origin_ns=1_600_000_000_123_456_789, rate=15.0, max_step=0.01)
    stamps = [clock.frame_stamp_ns(k) for k in range(100)]
    assert all(s % STAMP_RESOLUTION_NS == 0 for s in stamps)
    assert stamps[0] == 1_600_000_000_123_457_000
    periods = [b - a for a, b in zip(stamps, stamps[1:])]
    assert max(periods) - min(periods) <= STAMP_RESOLUTION_NS
    assert stamps[15] - stamps[0] == 1_000_000_000  # no drift: frame k is origin + k / rate


def test_clock_steps_reach_the_next_frame_without_long_steps():
    clock = LockstepClock(origin_ns=0, rate=15.0, max_step=0.01)
    start, end = clock.frame_stamp_ns(3), clock.frame_stamp_ns(4)
    steps = clock.steps(start, end)
    assert steps[-1] == end
    gaps = [b - a for a, b in zip([start] + steps, steps)]
    assert max(gaps) <= 10_000_000 and min(gaps) > 0
    assert len(steps) == 7  # 66.7 ms in steps of at most 10 ms
    assert clock.steps(end, end) == [] and clock.steps(end, start) == []


def test_bad_rate_or_step_is_refused_with_its_name():
    with pytest.raises(ValueError, match='frame rate'):
        LockstepClock(0, 0.0, 0.01)
    with pytest.raises(ValueError, match='clock step'):
        LockstepClock(0, 15.0, float('nan'))


def test_people_states_list_everyone_in_the_scene_with_what_the_camera_saw():
    from rgbd_people_tracking_tooling.harness.renderer import ScenarioRenderer
    scenario = parse_scenario({
        'depth_resolution': 'qqvga', 'room': {'x': [-4, 8], 'y': [-3, 3]},
        'people': [{'id': 1, 'path': [[3.0, 0.0]]},                      # in front of the camera
                   {'id': 2, 'path': [[-2.5, 0.0]]},                     # behind the robot
                   {'id': 3, 'path': [[2.0, 2.0], [2.0, 1.0]], 'start_time': 5.0}]})  # not there yet
    renderer = ScenarioRenderer(scenario)
    frame = renderer.render(0.0, (0.0, 0.0, 0.0))
    states = {s.id: s for s in people_states(renderer.scene, 0.0, [frame])}
    assert sorted(states) == [1, 2]
    assert states[1].in_view and states[1].visibility > 0.9
    assert (states[1].x, states[1].y) == pytest.approx((3.0, 0.0))
    assert not states[2].in_view and states[2].visibility == 0.0
    assert (states[2].x, states[2].y) == pytest.approx((-2.5, 0.0))


def _serialize(message):
    buffer = io.BytesIO()
    message.serialize(buffer)
    return buffer.getvalue()


def test_messages_are_byte_identical_to_the_bag_writers(tmp_path):
    pytest.importorskip('sensor_msgs.msg', reason='Debian package python3-sensor-msgs')
    tf2_msgs = pytest.importorskip('tf2_msgs.msg', reason='Debian package python3-tf2-msgs')
    genpy = pytest.importorskip('genpy', reason='Debian package python3-genpy')
    from rosbags.rosbag1 import Reader

    from rgbd_people_tracking_tooling.harness import frame_messages
    from rgbd_people_tracking_tooling.harness.bag_writer import ScenarioBagWriter
    from rgbd_people_tracking_tooling.harness.renderer import ScenarioRenderer

    scenario = replace(load_scenario('ci_short'), depth_resolution='qvga')
    renderer = ScenarioRenderer(scenario)
    sensor = renderer.scene.sensors[0]
    frame = renderer.render(0.5, (0.2, -0.1, 0.3), sensor)
    stamp_ns, seq = 1_600_000_000_500_000_000, 16
    bag_path = tmp_path / 'one.bag'
    with ScenarioBagWriter(bag_path, renderer.scene.sensors) as bag:
        bag.write_static_transforms(stamp_ns)
        bag.write_frame(frame, sensor, seq, stamp_ns, {})
    with Reader(bag_path) as reader:
        written = {connection.topic: raw for connection, _, raw in reader.messages()}

    stamp = genpy.Time(stamp_ns // 10**9, stamp_ns % 10**9)
    header = frame_messages.header(stamp, sensor.optical_frame, seq=seq)
    ours = {
        '/tf_static': tf2_msgs.TFMessage(frame_messages.static_transforms(renderer.scene.sensors, stamp)),
        '/camera/rgb/camera_info': frame_messages.camera_info(header, frame.rgb_camera),
        '/camera/rgb/image_color': frame_messages.image(header, frame.rgb, 'bgr8'),
        '/camera/depth_registered/points': frame_messages.organized_cloud(header, frame),
        '/camera/depth_registered/camera_info': frame_messages.camera_info(header, frame.depth_camera),
        '/camera/depth_registered/image_raw': frame_messages.depth_image(header, frame),
    }
    for topic, message in ours.items():
        assert _serialize(message) == bytes(written[topic]), topic
