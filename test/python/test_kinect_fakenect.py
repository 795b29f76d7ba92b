"""The built-in Kinect v1 driver (rgbd_people_tracking/kinect_driver) without a Kinect: the rendered
ci_short scenario, written as a fakenect recording (harness/fakenect_recording.py), replayed by the
driver under Debian's fakenect library (libfreenect-bin) through `tracking.launch sensor:=kinect`.
The graph must track the scenario's people as the bag of the same scenario does: CLEAR MOT against
the ground truth no more than MOTA_TOLERANCE below the offline run (`track_bag`) on the bag played on
the recording's timeline (stretched SLOWDOWN times: people a third as fast per second of stamp meet
the tracker's time constants differently, 96.5 % MOTA / 0 switches at full speed, 93.6 % / 2 at a
third), at most one ID switch more, every person of the scenario found, and detections in at least
90 % of the frames.

The recording plays at a third of its speed (a VGA depth image every 1/10 s leaves room on a busy CI machine),
after a lead-in of the first frame while the graph comes up. Its depth is the bag's qvga depth image
repeated to VGA (fakenect frames are 640x480), as raw 11-bit disparities that hold it exactly."""
import glob
import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from ros_graph_support import require_ros_graph

SLOWDOWN = 3.0
LEAD_IN = 5.0            # s of the first frame before the scenario: the graph comes up meanwhile
MOTA_TOLERANCE = 0.05    # live (wall clock, fakenect pace) vs offline (every frame, deterministic)
MIN_DETECTED_FRAMES = 0.9
CAMERA_INFO = '/camera/depth_registered/camera_info'
TOPICS = ['/tracker/results', '/detector/output', CAMERA_INFO]


def fakenect_library_dir():
    found = sorted(glob.glob('/usr/lib/*/fakenect/libfreenect.so*'))
    if not found:
        pytest.skip('needs fakenect: /usr/lib/<arch>/fakenect/libfreenect.so (apt-get install libfreenect-bin)')
    return str(Path(found[0]).parent)


def require_kinect_driver():
    prefixes = [p for p in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep) if p]
    if not any((Path(p) / 'lib' / 'librgbd_people_tracking_kinect_nodelet.so').is_file() for p in prefixes):
        pytest.skip('librgbd_people_tracking_kinect_nodelet.so was not built (libfreenect-dev missing at build time)')


def read_bag(path, topic):
    from rgbd_people_tracking_tooling.harness.evaluate import make_typestore, open_bag
    store = make_typestore()
    with open_bag(path) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        return [store.deserialize_ros1(raw, c.msgtype) for c, _, raw in reader.messages(connections=connections)]


def score(scenario, rows):
    from rgbd_people_tracking_tooling.harness import clear_mot, mot_files
    return clear_mot.evaluate_sequence(mot_files.read_ground_truth(scenario.ground_truth), rows, name=scenario.name,
                                       frames=[f.frame for f in mot_files.read_frames_file(scenario.frames)])


def test_fakenect_recording_through_the_graph_tracks_like_the_bag(tmp_path):
    require_ros_graph()
    require_kinect_driver()
    library_dir = fakenect_library_dir()
    from rgbd_people_tracking_tooling.architecture.processes import wait_until
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness import mot_files
    from rgbd_people_tracking_tooling.harness.evaluate import FrameIndex, _stamp_ns, tracks_from_messages
    from rgbd_people_tracking_tooling.harness.fakenect_recording import RENDERER_DISPARITY, write_recording_from_bag
    from rgbd_people_tracking_tooling.harness.scenario import load_scenario
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    from rgbd_people_tracking_tooling.harness.scene import Scene

    scenario = rendered_scenario('ci_short')
    recording = tmp_path / 'fakenect'
    frames, played = write_recording_from_bag(scenario.bag, recording, slowdown=SLOWDOWN, lead_in=LEAD_IN)
    sensor = Scene(load_scenario('ci_short')).sensors[0]
    sensor_pose = sensor.t_base_link @ sensor.t_link_optical  # the robot stands at the odom origin

    from rgbd_people_tracking_tooling.harness.bag_timeline import stretch_timeline
    slowed_bag = tmp_path / 'slowed.bag'
    stretch_timeline(scenario.bag, slowed_bag, SLOWDOWN)
    offline_file = tmp_path / 'offline.tracks.txt'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'track_bag', str(slowed_bag), '--out', str(offline_file),
                    '--quiet'], check=True, timeout=120)
    slowed_bag.unlink()
    offline = score(scenario, mot_files.read_tracks(offline_file))

    from rgbd_people_tracking_tooling.harness.geometry import quaternion_from_matrix
    q = quaternion_from_matrix(sensor_pose[:3, :3])
    with RosSession(tmp_path / 'ros') as ros:
        ros.start('odom_tf', ['rosrun', 'tf2_ros', 'static_transform_publisher', '0', '0', '0', '0', '0', '0', '1',
                              'odom', 'base_link'])
        ros.start('camera_tf', ['rosrun', 'tf2_ros', 'static_transform_publisher',
                                *(f'{v:.9f}' for v in sensor_pose[:3, 3]), *(f'{v:.9f}' for v in q),
                                'base_link', 'camera_rgb_optical_frame'])
        for name, value in RENDERER_DISPARITY.driver_params().items():  # the renderer's disparity model
            ros.run(f'set_{name}', ['rosparam', 'set', f'/camera/kinect_driver/{name}', str(value)])
        ros.record('recorder', TOPICS, tmp_path / 'live.bag')
        graph = ros.launch('graph', 'tracking.launch', {'sensor': 'kinect', 'output': 'screen'},
                           env_extra={'FAKENECT_PATH': str(recording),
                                      'LD_LIBRARY_PATH': os.pathsep.join(
                                          [library_dir] + [p for p in os.environ.get('LD_LIBRARY_PATH', '').split(
                                              os.pathsep) if p])})
        # The driver says so (on stderr, unbuffered) when the recording has ended.
        wait_until(lambda: 'end of a fakenect recording' in Path(graph.log_path).read_text(errors='replace')
                   or not graph.running(), 90.0 + LEAD_IN + frames * SLOWDOWN / 30.0, what='the end of the recording')
        assert graph.running(), f'roslaunch ended; log {graph.log_path}:\n{graph.log_tail()}'
        time.sleep(1.0)  # the last frames leave the pipeline
        ros.stop_recorders()
    log = Path(graph.log_path).read_text(errors='replace')  # complete once the processes ended
    # The manager once died of SIGSEGV at shutdown here (1 run in 6): a lingering subscription
    # destroyed an unloaded nodelet's InputGuard (test_input_guard).
    assert not ros.crashed_processes(), ros.crashed_processes()
    shutil.rmtree(recording)  # 90 MB

    infos = read_bag(tmp_path / 'live.bag', CAMERA_INFO)
    # The scenario is the last `frames` depth frames of the recording: the recorder, up before the
    # driver, may miss only the lead-in's first ones, and it is stopped after the recording's end.
    assert len(infos) > frames, f'{len(infos)} of {played} depth frames published; log:\n{log[-3000:]}'
    frame_stamps = [mot_files.FrameStamp(i + 1, 'camera', _stamp_ns(m.header.stamp))
                    for i, m in enumerate(infos[-frames:])]
    tracks = read_bag(tmp_path / 'live.bag', '/tracker/results')
    live = tracks_from_messages([(_stamp_ns(m.header.stamp), m) for m in tracks], frame_stamps)
    live_score = score(scenario, live.rows)

    index = FrameIndex(frame_stamps)
    with_people = len({index.frame_of('camera', _stamp_ns(m.header.stamp))
                       for m in read_bag(tmp_path / 'live.bag', '/detector/output') if m.detections} - {None})
    scores = (f'live MOTA {live_score.mota:.3f} IDSW {live_score.num_switches}, offline MOTA {offline.mota:.3f}; '
              f'{with_people} of {frames} frames with detections; {live.summary()}')
    print(scores)
    assert 'streaming Kinect #0' in log and '11-bit disparity' in log, log[-3000:]
    assert with_people >= MIN_DETECTED_FRAMES * frames, scores
    people = {row.id for row in mot_files.read_ground_truth(scenario.ground_truth)}
    assert len({row.id for row in live.rows}) >= len(people), scores
    assert live_score.mota >= offline.mota - MOTA_TOLERANCE, scores
    assert live_score.num_switches <= offline.num_switches + 1, scores


def test_without_a_kinect_the_driver_says_so_and_keeps_trying(tmp_path):
    """The real libfreenect with no Kinect on USB (as on a CI machine): a clear error, repeated while
    the driver retries, and the manager and the rest of the graph stay up."""
    require_ros_graph()
    require_kinect_driver()
    from rgbd_people_tracking_tooling.architecture.processes import wait_until
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    if glob.glob('/dev/bus/usb/*/*') and subprocess.run(['sh', '-c', 'lsusb 2>/dev/null | grep -qi 045e:02ae'],
                                                        check=False).returncode == 0:
        pytest.skip('a Kinect v1 (045e:02ae) is plugged in')
    with RosSession(tmp_path / 'ros') as ros:
        graph = ros.launch('graph', 'tracking.launch', {'sensor': 'kinect', 'output': 'screen'})
        log = lambda: Path(graph.log_path).read_text(errors='replace')  # noqa: E731
        wait_until(lambda: 'no Kinect #0 found' in log() or not graph.running(), 60.0, what='the driver\'s error')
        time.sleep(3.0)  # at least one retry
        assert graph.running(), f'roslaunch ended; log {graph.log_path}:\n{graph.log_tail()}'
        assert ros.node_pid('/rgbd_people_tracking_manager') > 0
    text = log()
    assert 'trying again every 2.0 s' in text, text[-3000:]
    assert 'is it plugged in' in text
