"""tracking.launch's camera presets: each driver:= (and sensor:=kinect) resolves, and its nodes read
that driver's topic names (roslaunch's own loader, no master); an unknown preset stops roslaunch
naming the choices; and the graph tracks from a bag whose topics carry realsense2_camera's names
(five_people.pcd as depth images, played renamed) with driver:=realsense2."""
import os
import subprocess
import time

import pytest

from ros_graph_support import require_ros_graph

PRESETS = {
    '': {'rgb': 'rgb/image_color', 'cloud': 'depth_registered/points', 'depth': None},
    'openni2': {'rgb': 'rgb/image_rect_color', 'cloud': 'depth_registered/points', 'depth': None},
    'freenect': {'rgb': 'rgb/image_rect_color', 'cloud': 'depth_registered/points', 'depth': None},
    'realsense2': {'rgb': 'color/image_raw', 'cloud': None, 'depth': 'aligned_depth_to_color/image_raw'},
}
REALSENSE_NAMES = {'/camera/rgb/image_color': '/camera/color/image_raw',
                   '/camera/rgb/camera_info': '/camera/color/camera_info',
                   '/camera/depth_registered/image_raw': '/camera/aligned_depth_to_color/image_raw',
                   '/camera/depth_registered/camera_info': '/camera/aligned_depth_to_color/camera_info'}
GROUND = '-0.0103586,0.997011,0.0765573,-1.26614'
FRAMES = 20


def launch_config(*args):
    import roslaunch.config
    import rospkg
    path = os.path.join(rospkg.RosPack().get_path('rgbd_people_tracking'), 'launch', 'tracking.launch')
    return roslaunch.config.load_config_default([(path, list(args))], None, verbose=False)


def voxel_grid_args(config):
    return [n for n in config.nodes if n.name == 'voxel_grid'][0].args


def remaps(config, name):
    [node] = [n for n in config.nodes if n.namespace == '/camera/' and n.name == name]
    return dict(node.remap_args)


def require_roslaunch():
    pytest.importorskip('roslaunch')
    if subprocess.run(['rospack', 'find', 'rgbd_people_tracking'], capture_output=True).returncode != 0:
        pytest.skip('rospack cannot find rgbd_people_tracking: source the workspace (devel/setup.bash)')


@pytest.mark.parametrize('driver', sorted(PRESETS))
def test_each_preset_reads_its_drivers_topics(driver):
    require_roslaunch()
    expected = PRESETS[driver]
    config = launch_config(f'driver:={driver}')
    detector = remaps(config, 'people_detector')
    assert detector['rgb/image_color'] == expected['rgb']
    [tracker] = [n for n in config.nodes if n.name == 'tracker']
    assert dict(tracker.remap_args)['image'] == '/camera/' + expected['rgb'], tracker
    if expected['depth']:  # the depth-image path: voxels and the organized cloud from the images
        voxels = remaps(config, 'voxel_grid')
        assert voxels['depth_registered/image_raw'] == expected['depth']
        assert 'rgbd_people_tracking/depth_image_voxel_filter' in voxel_grid_args(config)
        assert remaps(config, 'points_xyzrgb')['depth_registered/image_rect'] == expected['depth']
    else:
        assert remaps(config, 'voxel_grid')['~input'] == expected['cloud']
        assert not [n for n in config.nodes if n.name == 'points_xyzrgb']


def test_sensor_kinect_loads_the_driver_and_reads_images():
    require_roslaunch()
    config = launch_config('sensor:=kinect')
    [driver] = [n for n in config.nodes if n.name == 'kinect_driver']
    assert 'rgbd_people_tracking/kinect_driver' in driver.args and '/rgbd_people_tracking_manager' in driver.args
    assert config.params['/camera/kinect_driver/frame_id'].value == 'camera_rgb_optical_frame'
    assert 'rgbd_people_tracking/depth_image_voxel_filter' in voxel_grid_args(config)


@pytest.mark.parametrize('arg, message', [('driver:=realsense', 'driver:=realsense is not one of openni2, freenect'),
                                          ('sensor:=kinect2', 'sensor:=kinect2 is not kinect')])
def test_an_unknown_preset_is_refused_naming_the_choices(arg, message):
    require_roslaunch()
    result = subprocess.run(['roslaunch', '--nodes', 'rgbd_people_tracking', 'tracking.launch', arg],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode != 0
    assert message in result.stdout + result.stderr


def test_realsense2_names_give_tracks(tmp_path):
    require_ros_graph()
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness.evaluate import make_typestore, open_bag
    shared_data = os.environ.get('RGBD_PT_SHARED_DATA') or os.path.join(
        os.path.dirname(__file__), '..', '..', '..', 'shared', 'data')
    pcd = os.path.join(shared_data, 'five_people.pcd')
    if not os.path.exists(pcd):
        pytest.skip(f'needs {os.path.normpath(pcd)}')
    bag = tmp_path / 'five_people.bag'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'pcd_to_bag', pcd, str(bag), '--ground', GROUND, '--frames',
                    str(FRAMES), '--rate', '10', '--depth-images'], check=True, timeout=120)
    with RosSession(tmp_path / 'ros') as ros:
        graph = ros.launch('graph', 'tracking.launch', {'driver': 'realsense2', 'use_sim_time': 'true',
                                                        'output': 'screen'})
        ros.wait_for_subscriptions(list(REALSENSE_NAMES.values()), watch=[graph])
        ros.record('recorder', ['/tracker/results', '/detector/output'], tmp_path / 'out.bag')
        time.sleep(1.0)
        # --delay: the graph connects to the player's topics before the first frame (on a busy machine
        # the first second of frames went by before it had).
        player = ros.start('player', ['rosbag', 'play', '--clock', '--quiet', '--delay=1', str(bag)] +
                           [f'{ours}:={theirs}' for ours, theirs in REALSENSE_NAMES.items()])
        ros.wait_player(player, timeout=60)
        time.sleep(2.0)
        ros.stop_recorders()
    store = make_typestore()
    with open_bag(tmp_path / 'out.bag') as reader:
        messages = {}
        for connection, _, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(store.deserialize_ros1(raw, connection.msgtype))
    detections = messages.get('/detector/output', [])
    assert len(detections) >= 0.8 * FRAMES, f'{len(detections)} of {FRAMES} frames detected; log {graph.log_path}'
    assert all(len(a.detections) == 5 for a in detections), [len(a.detections) for a in detections]
    last = messages['/tracker/results'][-1]
    assert len([t for t in last.tracks if t.state in (1, 2)]) == 5, [(t.id, t.state) for t in last.tracks]
