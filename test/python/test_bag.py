"""Bags from render_scenario: readable by Debian's `rosbag info`, the right topics, types, counts,
stamps and layouts, and ground-truth files in the architecture.md format."""
import os
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from rosbags.rosbag1 import Reader

from rgbd_people_tracking_tooling.harness.bag_writer import make_typestore, package_msg_dir
from rgbd_people_tracking_tooling.harness.geometry import R_LINK_OPTICAL, quaternion_from_matrix
from rgbd_people_tracking_tooling.harness.mot_files import read_frames_file, read_ground_truth
from rgbd_people_tracking_tooling.harness.render import main, render_scenario
from rgbd_people_tracking_tooling.harness.scenario import load_scenario

FRAMES = 4
ROSBAG = '/usr/bin/rosbag'
PER_FRAME_TOPICS = {
    'rgb/camera_info': 'sensor_msgs/CameraInfo', 'rgb/image_color': 'sensor_msgs/Image',
    'rgb/image_color/compressed': 'sensor_msgs/CompressedImage',
    'depth_registered/points': 'sensor_msgs/PointCloud2',
    'depth_registered/camera_info': 'sensor_msgs/CameraInfo', 'depth_registered/image_raw': 'sensor_msgs/Image'}
FRAME_ORDER = ['/tf', '/camera/rgb/camera_info', '/camera/rgb/image_color', '/camera/rgb/image_color/compressed',
               '/camera/depth_registered/points', '/camera/depth_registered/camera_info',
               '/camera/depth_registered/image_raw', '/ground_truth']


@pytest.fixture(scope='module')
def rendered(tmp_path_factory):
    scenario = replace(load_scenario('ci_short'), frames=FRAMES, depth_resolution='qqvga')
    stats = render_scenario(scenario, tmp_path_factory.mktemp('bag'), progress=False)
    return scenario, stats


def _messages(bag_path):
    types = make_typestore()
    with Reader(bag_path) as reader:
        for connection, stamp, data in reader.messages():
            yield connection.topic, stamp, types.deserialize_ros1(data, connection.msgtype)


def test_rosbag_info_reads_the_bag_with_every_topic(rendered):
    if not os.access(ROSBAG, os.X_OK):
        pytest.skip(f'{ROSBAG} missing (Debian package python3-rosbag)')
    _, stats = rendered
    env = dict(os.environ, PATH='/usr/bin:' + os.environ.get('PATH', ''))
    result = subprocess.run([ROSBAG, 'info', '--yaml', str(stats.bag)], capture_output=True, text=True,
                            env=env, timeout=60)
    assert result.returncode == 0, result.stderr
    info = yaml.safe_load(result.stdout)
    topics = {t['topic']: (t['type'], t['messages']) for t in info['topics']}
    expected = {f'/camera/{name}': (kind, FRAMES) for name, kind in PER_FRAME_TOPICS.items()}
    expected.update({'/tf': ('tf2_msgs/TFMessage', FRAMES), '/tf_static': ('tf2_msgs/TFMessage', 1),
                     '/ground_truth': ('rgbd_people_tracking/TrackArray', FRAMES)})
    assert topics == expected


def test_compressed_bag_is_readable_by_rosbag(tmp_path):
    if not os.access(ROSBAG, os.X_OK):
        pytest.skip(f'{ROSBAG} missing (Debian package python3-rosbag)')
    scenario = replace(load_scenario('ci_short'), frames=2, depth_resolution='qqvga')
    stats = render_scenario(scenario, tmp_path, progress=False, compression='bz2')
    env = dict(os.environ, PATH='/usr/bin:' + os.environ.get('PATH', ''))
    result = subprocess.run([ROSBAG, 'info', '--yaml', str(stats.bag)], capture_output=True, text=True,
                            env=env, timeout=60)
    assert result.returncode == 0, result.stderr
    info = yaml.safe_load(result.stdout)
    assert info['compression'] == 'bz2' and info['messages'] == 1 + 2 * len(FRAME_ORDER)


def test_track_array_md5_matches_genmsg(rendered):
    genmsg = pytest.importorskip('genmsg.msg_loader')
    gentools = pytest.importorskip('genmsg.gentools')
    share = Path('/usr/share')
    if not (share / 'std_msgs' / 'msg' / 'Header.msg').is_file():
        pytest.skip('/usr/share/std_msgs/msg/Header.msg missing (Debian ROS message packages)')
    context = genmsg.MsgContext.create_default()
    search = {'rgbd_people_tracking': [str(package_msg_dir())]}
    search.update({pkg: [str(share / pkg / 'msg')] for pkg in ('std_msgs', 'geometry_msgs', 'sensor_msgs')})
    spec = genmsg.load_msg_by_type(context, 'rgbd_people_tracking/TrackArray', search)
    genmsg.load_depends(context, spec, search)
    types = make_typestore()
    assert types.generate_msgdef('rgbd_people_tracking/msg/TrackArray', ros_version=1)[1] == \
        gentools.compute_md5(context, spec)


def test_frames_share_one_stamp_and_seq_in_a_fixed_order(rendered):
    _, stats = rendered
    messages = list(_messages(stats.bag))
    assert messages[0][0] == '/tf_static'
    frames = [messages[1 + k * len(FRAME_ORDER):1 + (k + 1) * len(FRAME_ORDER)] for k in range(FRAMES)]
    for index, frame in enumerate(frames, 1):
        assert [topic for topic, _, _ in frame] == FRAME_ORDER
        stamps = {stamp for _, stamp, _ in frame}
        assert len(stamps) == 1
        for topic, stamp, message in frame:
            header = message.transforms[0].header if topic == '/tf' else message.header
            assert header.stamp.sec * 10 ** 9 + header.stamp.nanosec == stamp
            if topic != '/tf':
                assert header.seq == index
    assert frames[1][0][1] - frames[0][0][1] == pytest.approx(1e9 / 30, abs=1)


def test_cloud_is_organized_xyzrgb_matching_depth_and_image(rendered):
    scenario, stats = rendered
    by_topic = {}
    for topic, _, message in _messages(stats.bag):
        by_topic.setdefault(topic, message)
    cloud = by_topic['/camera/depth_registered/points']
    depth_msg = by_topic['/camera/depth_registered/image_raw']
    image = by_topic['/camera/rgb/image_color']
    info = by_topic['/camera/depth_registered/camera_info']
    assert (cloud.width, cloud.height) == (160, 120) and (image.width, image.height) == (640, 480)
    assert cloud.header.frame_id == image.header.frame_id == 'camera_rgb_optical_frame'
    assert [(f.name, f.offset, f.datatype, f.count) for f in cloud.fields] == \
        [('x', 0, 7, 1), ('y', 4, 7, 1), ('z', 8, 7, 1), ('rgb', 16, 7, 1)]
    assert cloud.point_step == 32 and cloud.row_step == 32 * 160 and not cloud.is_dense
    assert depth_msg.encoding == '32FC1' and image.encoding == 'bgr8'
    assert list(info.K) == pytest.approx([525 / 4, 0, 319.5 / 4, 0, 525 / 4, 239.5 / 4, 0, 0, 1])
    points = np.frombuffer(bytes(cloud.data), np.float32).reshape(120, 160, 8)
    depth = np.frombuffer(bytes(depth_msg.data), np.float32).reshape(120, 160)
    assert np.array_equal(points[..., 2], depth, equal_nan=True)
    assert 0.3 < np.isfinite(depth).mean() < 0.999
    assert np.isnan(points[..., 0][np.isnan(depth)]).all()
    # x = (u - cx) / fx * z
    v, u = (int(i) for i in np.argwhere(np.isfinite(depth))[len(np.argwhere(np.isfinite(depth))) // 2])
    assert points[v, u, 0] == pytest.approx((u - 319.5 / 4) / (525 / 4) * depth[v, u], rel=1e-5)
    bgr = np.frombuffer(bytes(image.data), np.uint8).reshape(480, 640, 3)
    packed = points[..., 4].copy().view(np.uint32)
    b, g, r = bgr[4 * v, 4 * u]
    assert packed[v, u] == (int(r) << 16) | (int(g) << 8) | int(b)


def test_static_transforms_chain_base_to_optical(rendered):
    scenario, stats = rendered
    static = next(message for topic, _, message in _messages(stats.bag) if topic == '/tf_static')
    pairs = [(t.header.frame_id, t.child_frame_id) for t in static.transforms]
    assert pairs == [('base_link', 'camera_link'), ('camera_link', 'camera_rgb_optical_frame')]
    optical = static.transforms[1].transform.rotation
    # optical z (forward) is the link's x: the rotation of R_LINK_OPTICAL
    expected = quaternion_from_matrix(R_LINK_OPTICAL)
    assert [optical.x, optical.y, optical.z, optical.w] == pytest.approx(list(expected))
    mount = static.transforms[0].transform.translation
    assert (mount.x, mount.y, mount.z) == pytest.approx(scenario.sensors[0].mount)


def test_ground_truth_file_and_topic_agree(rendered):
    _, stats = rendered
    lines = stats.ground_truth.read_text().splitlines()
    assert len(lines) == stats.person_instances > 0
    rows = []
    for line in lines:
        fields = line.split(',')
        assert len(fields) == 10
        rows.append((int(fields[0]), int(fields[1])) + tuple(float(v) for v in fields[2:]))
    assert {row[0] for row in rows} <= set(range(1, FRAMES + 1))
    assert all(0.0 <= row[6] <= 1.0 and row[9] == 0.0 for row in rows)
    assert len(read_ground_truth(stats.ground_truth)) == len(rows)      # the evaluator reads it
    topic_rows = []
    for topic, _, message in _messages(stats.bag):
        if topic == '/ground_truth':
            assert message.header.frame_id == 'odom'
            topic_rows += [(message.header.seq, t.id, t.position.x, t.position.y, t.confidence) for t in message.tracks]
    assert [(r[0], r[1]) for r in topic_rows] == [(r[0], r[1]) for r in rows]
    for from_topic, from_file in zip(topic_rows, rows):
        assert from_topic[2:4] == pytest.approx(from_file[7:9], abs=1e-4)
        assert from_topic[4] == pytest.approx(from_file[6], abs=1e-4)
    index = read_frames_file(stats.frame_index)     # the evaluator's reader
    assert [f.frame for f in index] == list(range(1, FRAMES + 1))
    assert {f.namespace for f in index} == {'camera'}
    stamps = [stamp for topic, stamp, _ in _messages(stats.bag) if topic == '/camera/rgb/image_color']
    assert [f.stamp_ns for f in index] == stamps


def test_three_sensors_count_frames_over_all_sensors(tmp_path):
    scenario = replace(load_scenario('three_sensors'), frames=2, depth_resolution='qqvga')
    stats = render_scenario(scenario, tmp_path, progress=False)
    by_frame = {f.frame: (f.namespace, f.stamp_ns) for f in read_frames_file(stats.frame_index)}
    assert [by_frame[k][0] for k in range(1, 7)] == ['cam1', 'cam2', 'cam3'] * 2
    stamps = [by_frame[k][1] for k in range(1, 7)]
    assert stamps == sorted(stamps) and len(set(stamps)) == 6
    counts = {}
    seqs = {}
    for topic, _, message in _messages(stats.bag):
        counts[topic] = counts.get(topic, 0) + 1
        if topic.endswith('/rgb/image_color'):
            seqs[message.header.seq] = topic.split('/')[1]
            assert (message.width, message.height) == (480, 640)
    assert all(counts[f'/{cam}/depth_registered/points'] == 2 for cam in ('cam1', 'cam2', 'cam3'))
    assert counts['/ground_truth'] == 6 and counts['/tf'] == 6
    assert seqs == {k: by_frame[k][0] for k in range(1, 7)}


def test_command_line_renders_and_reports(tmp_path, capsys):
    assert main(['ci_short', '--out', str(tmp_path), '--frames', '2', '--resolution', 'qqvga',
                 '--no-progress']) == 0
    out = capsys.readouterr().out
    assert 'ci_short.bag: 2 RGB frames, depth qqvga' in out and 'frames/s' in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ['ci_short.bag', 'ci_short.frames.txt', 'ci_short.gt.txt']
    assert main(['no_such_scenario', '--out', str(tmp_path)]) == 2
    assert 'no such scenario' in capsys.readouterr().err
    assert main(['--list']) == 0
    assert 'three_sensors' in capsys.readouterr().out


def test_script_is_executable_with_a_python_shebang():
    script = Path(__file__).resolve().parents[2] / 'test' / 'tooling' / 'scripts' / 'render_scenario'
    assert os.access(script, os.X_OK)
    assert script.read_text().startswith('#!/usr/bin/env python3')
    assert shutil.which('python3')
