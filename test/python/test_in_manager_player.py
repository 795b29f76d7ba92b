"""The architecture benchmark's "sensors in the manager" row: the bag played from inside the nodelet
manager (tooling's manager_with_player) with the launch's nodelets loaded into it
(multi_sensor.launch start_manager:=false), as camera driver nodelets in the manager would feed the
graph. Every sensor's frames must reach the detectors and the tracks must score as with rosbag play.
"""
import pytest

from ros_graph_support import CAMERAS, require_ros_graph, three_sensors

from rgbd_people_tracking_tooling.architecture.graph_runs import run_scenario
from rgbd_people_tracking_tooling.architecture.recorded_output import evaluate_tracking
from rgbd_people_tracking_tooling.harness import mot_files

GRAPH_ARGS = {'depth_images': 'true'}
MAX_MOTA_GAP = 0.05


@pytest.mark.realtime  # three sensors' frames counted against real time
def test_bag_played_inside_the_manager_feeds_every_module(tmp_path):
    require_ros_graph()
    scenario = three_sensors()
    frames_per_camera = {c: sum(1 for f in mot_files.read_frames_file(scenario.frames) if f.namespace == c)
                         for c in CAMERAS}
    inside = run_scenario(scenario, tmp_path / 'inside', CAMERAS, extra_args=GRAPH_ARGS, player_in_manager=True)
    outside = run_scenario(scenario, tmp_path / 'rosbag_play', CAMERAS, extra_args=GRAPH_ARGS)
    for camera, frames in frames_per_camera.items():
        got = inside.run.detection_frames(f'{camera}_rgb_optical_frame')
        assert got >= 0.9 * frames, f'{inside.output_bag}: {got} of {frames} {camera} frames detected'
    with_player, with_rosbag = evaluate_tracking(scenario, inside.output_bag), \
        evaluate_tracking(scenario, outside.output_bag)
    scores = f'inside the manager: MOTA {with_player.mota:.3f}; rosbag play: MOTA {with_rosbag.mota:.3f}'
    assert with_player.mota > 0.8, scores
    assert abs(with_player.mota - with_rosbag.mota) <= MAX_MOTA_GAP, scores


def test_the_player_refuses_more_than_one_host(tmp_path):
    with pytest.raises(ValueError, match='one host'):
        run_scenario(three_sensors(), tmp_path, CAMERAS, use_nodelets=False, player_in_manager=True)
