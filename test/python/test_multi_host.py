"""Detection modules on other hosts: four network namespaces on this machine act as four hosts. The
ROS master and the tracker run on the hub, one detection module (its own nodelet manager) on each of
three sensor hosts; the three_sensors scenario is played on the hub. The tracks must come out and
score as the same graph on one host does.

Needs root (or CAP_NET_ADMIN) for `ip netns`; skips with the reason otherwise. Namespaces and every
process in them are removed however the test ends (VirtualHosts.close, also on SIGTERM and exit).
"""
import pytest

from ros_graph_support import CAMERAS, require_ros_graph, three_sensors

from rgbd_people_tracking_tooling.architecture.graph_runs import run_scenario
from rgbd_people_tracking_tooling.architecture.recorded_output import evaluate_tracking
from rgbd_people_tracking_tooling.architecture.virtual_hosts import HUB, VirtualHosts, network_namespaces_available
from rgbd_people_tracking_tooling.harness import mot_files

MAX_MOTA_GAP = 0.05
# Each sensor host's frames must get through, not all of them: the run is 3 s long, and one stall of
# the machine (in a CI run all three cameras lost 0.2-0.4 s of frames at the same moment, 0.8 s into
# the play) costs 10-15 % of them. Frame rates and drops are the architecture benchmark's figures.
MIN_FRAMES_THROUGH = 0.75
# Registered depth images in (depth_image_voxel_filter), as a robot with three VGA sensors would run:
# XYZRGB clouds are 9.8 MB per frame, 880 MB/s for three sensors, and pushing them through the virtual
# network on a 2-core machine made the first second drop 10 % of a camera's frames, on one host as on
# three. What is compared here is where the modules run, not how much the machine can copy.
GRAPH_ARGS = {'depth_images': 'true'}


def publisher_addresses(ros, topic):
    """The hosts (IP addresses) of the nodes publishing `topic`, asked on the master's host."""
    code, text = ros.master_tool('publishers', ['publishers', topic])
    assert code == 0, text
    return sorted(text.split())


@pytest.mark.realtime  # three sensors' frames through virtual networks, counted against real time
def test_modules_on_three_hosts_track_like_one_host(tmp_path):
    require_ros_graph()
    available, why = network_namespaces_available()
    if not available:
        pytest.skip(f'network namespaces unavailable ({why}); run as root to test several hosts')
    scenario = three_sensors()
    frames_per_camera = {c: sum(1 for f in mot_files.read_frames_file(scenario.frames) if f.namespace == c)
                         for c in CAMERAS}

    def ask_where_modules_run(ros, notes):
        notes['publishers'] = publisher_addresses(ros, '/detector/output')

    with VirtualHosts(CAMERAS, tmp_path / 'net') as hosts:
        for host in CAMERAS:
            assert hosts.reachable(host, HUB), f'{host} cannot reach the hub'
        spread = run_scenario(scenario, tmp_path / 'three_hosts', CAMERAS, hosts=hosts, extra_args=GRAPH_ARGS,
                              during_play=ask_where_modules_run)
        seen = {h: hosts.address(h) for h in CAMERAS}
    # The same graph, everything on this one host (loopback).
    single = run_scenario(scenario, tmp_path / 'one_host', CAMERAS, extra_args=GRAPH_ARGS)

    assert spread.notes['publishers'] == sorted(seen.values()), \
        f'/detector/output publishers {spread.notes["publishers"]} are not the sensor hosts {seen}'
    for result in (single, spread):
        for camera, frames in frames_per_camera.items():
            got = result.run.detection_frames(f'{camera}_rgb_optical_frame')
            assert got >= MIN_FRAMES_THROUGH * frames, \
                f'{result.output_bag}: {got} of {frames} {camera} frames detected'
        assert len(result.run.tracks) >= MIN_FRAMES_THROUGH * sum(frames_per_camera.values()), 'tracker output frames'
    one, three = evaluate_tracking(scenario, single.output_bag), evaluate_tracking(scenario, spread.output_bag)
    scores = (f'one host: MOTA {one.mota:.3f} MOTP {one.motp:.3f} IDSW {one.num_switches}; '
              f'three hosts: MOTA {three.mota:.3f} MOTP {three.motp:.3f} IDSW {three.num_switches}')
    print(scores)
    assert three.num_matches > 0, f'no track matched the ground truth: {scores}'
    assert abs(three.mota - one.mota) <= MAX_MOTA_GAP, scores
