"""`roslaunch --ros-args` on each launch file documents every argument a user can set (none listed
as "undocumented"), and the arguments the README tells users to pass exist."""
import subprocess

import pytest

from ros_graph_support import REPO, require_ros_graph

LAUNCH_FILES = sorted((REPO / 'launch').glob('*.launch'))


def ros_args(launch_file):
    require_ros_graph()
    result = subprocess.run(['roslaunch', '--ros-args', str(launch_file)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return result.stdout


@pytest.mark.parametrize('launch_file', LAUNCH_FILES, ids=lambda p: p.name)
def test_every_argument_is_documented(launch_file):
    listing = ros_args(launch_file)
    arguments = [line for line in listing.splitlines() if line.startswith('  ')]
    assert arguments, listing
    undocumented = [line.split(':')[0].strip() for line in arguments if line.endswith(': undocumented')]
    assert not undocumented, f'{launch_file.name}: no doc= for {undocumented}'


@pytest.mark.parametrize('argument', ['bag', 'use_nodelets', 'ground', 'sensor_height', 'depth_images', 'svm_file',
                                      'respawn', 'tracks_file', 'follower', 'target_id', 'rviz', 'loop',
                                      'bag_required'])
def test_the_arguments_the_readme_uses_exist(argument):
    listing = ros_args(REPO / 'launch' / 'tracking.launch')
    assert any(line.strip().startswith(argument + ':') or line.strip().startswith(argument + ' (')
               for line in listing.splitlines()), listing
    assert f'{argument}:=' in (REPO / 'README.md').read_text()
