"""The package as a user installs it: the install target of the existing build (its objects reused)
into a fresh prefix under a temporary folder (DESTDIR), then, with only <prefix>/setup.bash sourced
(no devel space, no source tree on any path):

- the five_people rostest (test/rostest/five_people_nodelets.test: the real Kinect frame played
  through the nodelets comes out as five people per frame in the fixed frame);
- `roslaunch rgbd_people_tracking tracking.launch ground:=estimate bag:=...` on five_people.pcd made
  into a bag by the installed pcd_to_bag: a ground plane is published, people are tracked, and no
  node fails to launch.

Skips, naming the file, when ../shared/data/five_people.pcd is absent, and when no built workspace
is found ($RGBD_PT_WORKSPACE, set by the Makefile, or the devel space on CMAKE_PREFIX_PATH).
"""
import os
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get('RGBD_PT_SHARED_DATA') or REPO.parent / 'shared' / 'data')
PCD = SHARED / 'five_people.pcd'
PATH_VARIABLES = ('CMAKE_PREFIX_PATH', 'ROS_PACKAGE_PATH', 'PYTHONPATH', 'LD_LIBRARY_PATH', 'PKG_CONFIG_PATH', 'PATH')
GROUND = '-0.0103586,0.997011,0.0765573,-1.26614'  # the rostest's: pcd_to_bag puts the sensor over base_link with it
LAUNCH_FAILURE = 'cannot launch node'


def workspace():
    if os.environ.get('RGBD_PT_WORKSPACE'):
        return Path(os.environ['RGBD_PT_WORKSPACE'])
    for prefix in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep):
        if prefix.endswith('devel') and (Path(prefix).parent / 'build' / 'CMakeCache.txt').is_file():
            return Path(prefix).parent
    return None


def cache_value(cache, key):
    for line in cache.read_text().splitlines():
        if line.startswith(key + ':'):
            return line.split('=', 1)[1]
    return None


def without_workspace(env, ws):
    """env with every entry under the workspace (devel, src, build) or the checkout dropped from the
    path variables."""
    own = (str(ws) + os.sep, str(REPO) + os.sep)
    cleaned = dict(env)
    for name in PATH_VARIABLES:
        if name in env:
            cleaned[name] = os.pathsep.join(p for p in env[name].split(os.pathsep)
                                            if p and not (p + os.sep).startswith(own))
    return cleaned


@pytest.fixture(scope='module')
def install_space(tmp_path_factory):
    """Installs once for the module; yields (prefix, environment of a shell that sourced only it)."""
    if not PCD.is_file():
        pytest.skip(f'needs {PCD}')
    ws = workspace()
    if ws is None or not (ws / 'build' / 'CMakeCache.txt').is_file():
        pytest.skip('no built catkin workspace: run `make build` (or set RGBD_PT_WORKSPACE)')
    build = ws / 'build'
    configured_prefix = Path(cache_value(build / 'CMakeCache.txt', 'CMAKE_INSTALL_PREFIX'))
    destdir = tmp_path_factory.mktemp('destdir')
    started = time.monotonic()
    # Without the devel space in the environment, so that a re-configuration on the way does not
    # record it as an underlay of the install space.
    # Nor the flags of a calling make (`make -n test` would make the install a dry run).
    install_env = {name: value for name, value in without_workspace(os.environ, ws).items()
                   if name not in ('MAKEFLAGS', 'MFLAGS', 'MAKELEVEL', 'MAKEOVERRIDES')}
    installed = subprocess.run(['cmake', '--build', str(build), '--target', 'install', '--', '-j2'],
                               env=dict(install_env, DESTDIR=str(destdir)), capture_output=True, text=True)
    assert installed.returncode == 0, f'install failed:\n{installed.stdout[-3000:]}\n{installed.stderr[-3000:]}'
    print(f'install target: {time.monotonic() - started:.1f} s')
    prefix = destdir / configured_prefix.relative_to('/')
    assert (prefix / 'setup.bash').is_file(), f'no setup.bash in {prefix}'

    ros_home = tmp_path_factory.mktemp('ros_home')
    bare = {'HOME': os.environ.get('HOME', str(ros_home)), 'ROS_HOME': str(ros_home), 'LANG': 'C.UTF-8',
            'PATH': os.pathsep.join([str(Path(sys.executable).parent), '/usr/bin', '/bin']),
            'RGBD_PT_SHARED_DATA': str(SHARED), 'PYTHONDONTWRITEBYTECODE': '1'}
    dump = subprocess.run(['bash', '-c', f'source "{prefix}/setup.bash" && env -0'], env=bare,
                          capture_output=True, check=True)
    sourced = dict(item.split('=', 1) for item in dump.stdout.decode().split('\0') if '=' in item)
    # catkin chains the workspaces on CMAKE_PREFIX_PATH when the build was configured as underlays of
    # the install space: a build last configured from a shell that had sourced devel/setup.bash
    # brings the devel space (and the source tree) back. Those entries are not the install's.
    yield prefix, without_workspace(sourced, ws)


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def test_the_installed_package_holds_the_product_and_not_the_tooling(install_space):
    prefix, env = install_space
    found = subprocess.run(['rospack', 'find', 'rgbd_people_tracking'], env=env, capture_output=True, text=True)
    assert Path(found.stdout.strip()) == prefix / 'share' / 'rgbd_people_tracking', found
    programs = prefix / 'lib' / 'rgbd_people_tracking'
    for program in ('ground_initialization', 'nodelet_loader', 'track_bag', 'pcd_to_bag', 'detect_cloud',
                    'person_follower'):
        assert os.access(programs / program, os.X_OK), f'{program} is not installed in {programs}'
    for tool in ('render_scenario', 'evaluate_tracks', 'benchmark_detector', 'demo', 'synthetic_sensor'):
        assert not (programs / tool).exists(), f'the tooling {tool} is installed with the product'
    python = subprocess.run([sys.executable, '-c', 'import rgbd_people_tracking.follower.person_follower, '
                             'rgbd_people_tracking.msg; import importlib.util as u; '
                             'print(u.find_spec("rgbd_people_tracking_tooling"))'],
                            env=env, capture_output=True, text=True, cwd=prefix)
    assert python.returncode == 0, python.stderr
    assert python.stdout.strip() == 'None', 'the tooling package is importable from the install space'


def test_five_people_rostest_runs_from_the_install_space(install_space, tmp_path):
    prefix, env = install_space
    # The rostest's test node lives in test/rostest, which is not installed: a throw-away package
    # on ROS_PACKAGE_PATH holds it, and the .test file is the repository's with that package named.
    check_package = tmp_path / 'packages' / 'rgbd_people_tracking_install_check'
    check_package.mkdir(parents=True)
    (check_package / 'package.xml').write_text(textwrap.dedent('''\
        <?xml version="1.0"?>
        <package format="2">
          <name>rgbd_people_tracking_install_check</name><version>0.0.0</version>
          <description>test nodes of rgbd_people_tracking, for test_install_space.py</description>
          <maintainer email="none@invalid">none</maintainer><license>BSD-3-Clause</license>
        </package>
        '''))
    for script in ('five_people_detection.py', 'graph_ready.py'):
        shutil.copy(REPO / 'test' / 'rostest' / script, check_package / script)
    test_file = check_package / 'five_people_nodelets.test'  # rostest names it after its package
    original = (REPO / 'test' / 'rostest' / 'five_people_nodelets.test').read_text()
    node = 'pkg="rgbd_people_tracking" type="five_people_detection.py"'
    assert node in original
    test_file.write_text(original.replace(node, node.replace('"rgbd_people_tracking"', f'"{check_package.name}"')))
    run_env = dict(env, ROS_PACKAGE_PATH=os.pathsep.join([str(check_package.parent), env.get('ROS_PACKAGE_PATH', '')]))
    completed = subprocess.run(['rostest', str(test_file)], env=run_env, capture_output=True, text=True,
                               timeout=240)
    output = completed.stdout + completed.stderr
    assert LAUNCH_FAILURE not in output, output[-4000:]
    assert completed.returncode == 0 and 'RESULT: SUCCESS' in output, output[-4000:]
    assert 'SUMMARY' in output and '* TESTS: 1' in output, output[-4000:]


PROBE = '''
import sys, time
import rospy
from geometry_msgs.msg import PoseArray
from rgbd_people_tracking.msg import GroundPlaneStamped
rospy.init_node('install_space_probe')
planes, people = [], []
rospy.Subscriber('/camera/ground_initialization/output', GroundPlaneStamped, planes.append)
rospy.Subscriber('/tracker/poses', PoseArray, lambda m: people.append(len(m.poses)))
deadline = time.time() + float(sys.argv[1])
while time.time() < deadline and not (planes and people and max(people) > 0):
    time.sleep(0.2)
print('planes', len(planes), 'most people', max(people, default=0), flush=True)
'''


def test_tracking_launch_with_estimated_ground_runs_from_the_install_space(install_space, tmp_path):
    prefix, env = install_space
    bag = tmp_path / 'five_people.bag'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'pcd_to_bag', str(PCD), str(bag), '--ground', GROUND,
                    '--frames', '20', '--rate', '5'], env=env, check=True, capture_output=True, timeout=60)
    port = free_port()
    run_env = dict(env, ROS_MASTER_URI=f'http://127.0.0.1:{port}', ROS_IP='127.0.0.1')
    run_env.pop('ROS_HOSTNAME', None)
    log = tmp_path / 'roslaunch.log'
    with open(log, 'w') as log_file:
        launch = subprocess.Popen(['roslaunch', '-p', str(port), 'rgbd_people_tracking', 'tracking.launch',
                                   'ground:=estimate', f'bag:={bag}', 'loop:=true', 'output:=screen'],
                                  env=run_env, stdout=log_file, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            probe = subprocess.run([sys.executable, '-c', PROBE, '90'], env=run_env, capture_output=True, text=True,
                                   timeout=150)
        finally:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                launch.wait()
    output = log.read_text()
    assert LAUNCH_FAILURE not in output, output[-4000:]
    assert probe.returncode == 0, probe.stderr[-3000:]
    counts = [line.split() for line in probe.stdout.splitlines() if line.startswith('planes ')]
    assert counts, f'the probe printed no counts:\n{probe.stdout[-2000:]}\n{probe.stderr[-2000:]}'
    planes, people = int(counts[-1][1]), int(counts[-1][4])
    assert planes >= 1, f'no ground plane from ground_initialization; roslaunch log:\n{output[-4000:]}'
    assert people >= 1, f'no tracked person on /tracker/poses; roslaunch log:\n{output[-4000:]}'
