"""`rosrun rgbd_people_tracking NODE --help` prints what the rospy node subscribes, publishes and reads,
and exits 0 at once, even with no master running (a plain rospy node would wait for one)."""
import os
import subprocess

import pytest

from ros_graph_support import require_ros_graph


@pytest.mark.parametrize('node, says', [
    ('person_follower', 'cmd_vel'),
    ('diff_drive_sim', 'odom'),
    ('record_tracks', 'tracks_file'),
    ('synthetic_sensor', 'clock'),
])
def test_help_without_a_master(node, says):
    require_ros_graph()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:1')  # nothing listens there
    result = subprocess.run(['rosrun', 'rgbd_people_tracking', node, '--help'], capture_output=True, text=True,
                            timeout=30, env=env)
    assert result.returncode == 0, result.stderr
    assert f'rospy node `{node}`' in result.stdout and says in result.stdout
    assert 'NAME:=NEW' in result.stdout
