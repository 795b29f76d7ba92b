"""The tracking graph over a rendered scenario, the way the architecture tests and benchmark run it:
multi_sensor.launch on one host, or its pieces spread over virtual hosts (the tracker with the
master on the hub, one detection module per sensor host), a recorder of the graph's output, and the
scenario's bag played into it.

    result = run_scenario(scenario, work_dir, cameras=['cam1', 'cam2', 'cam3'], hosts=None)
    result.run.detection_frames(), evaluate_tracking(scenario, result.output_bag)
"""
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from .recorded_output import DETECTIONS_TOPIC, DIAGNOSTICS_TOPIC, TRACKS_TOPIC, read_recorded_run
from .ros_session import PACKAGE, RosSession
from .virtual_hosts import HUB

RECORDED_TOPICS = (TRACKS_TOPIC, DETECTIONS_TOPIC, DIAGNOSTICS_TOPIC)


def input_topics(cameras, depth_images=False):
    """What the bag must play for these sensors: clouds, or registered depth images."""
    topics = ['/tf', '/tf_static']
    for camera in cameras:
        topics += [f'/{camera}/rgb/image_color', f'/{camera}/rgb/camera_info']
        topics += [f'/{camera}/depth_registered/image_raw', f'/{camera}/depth_registered/camera_info'] \
            if depth_images else [f'/{camera}/depth_registered/points']
    return topics


def subscribed_when_ready(cameras, tracker=True, depth_images=False):
    """Topics that have subscribers once every module of the graph is loaded."""
    topics = [DETECTIONS_TOPIC] if tracker else []
    for camera in cameras:
        topics += [f'/{camera}/voxel_grid/output', f'/{camera}/rgb/image_color', f'/{camera}/rgb/camera_info']
        # depth images go straight to voxels (depth_image_voxel_filter): nothing reads a cloud
        topics.append(f'/{camera}/depth_registered/image_raw' if depth_images else f'/{camera}/depth_registered/points')
    return topics


@dataclass
class ScenarioRun:
    output_bag: Path
    log_dir: Path
    wall_seconds: float
    run: object = None                 # RecordedRun
    notes: dict = field(default_factory=dict)         # what `during_play` reported


def launch_graph(ros, cameras, hosts=None, use_nodelets=True, extra_args=None, env=None):
    """multi_sensor.launch on the session's host, or the tracker on the hub and one module per host
    (`hosts`: a VirtualHosts whose host names are the camera names)."""
    common = {'use_sim_time': 'true', 'use_nodelets': str(use_nodelets).lower(), 'output': 'screen'}
    common.update(extra_args or {})
    if hosts is None:
        return [ros.launch('graph', 'multi_sensor.launch', dict(common, cameras=' '.join(cameras)), env_extra=env)]
    launches = [ros.launch('tracker_host', 'multi_sensor.launch', dict(common, detection='false'), host=HUB,
                           env_extra=env)]
    for camera in cameras:
        launches.append(ros.launch(f'{camera}_host', 'multi_sensor.launch',
                                   dict(common, tracker='false', cameras=camera, manager=f'{camera}_manager'),
                                   host=camera, env_extra=env))
    return launches


MANAGER = 'rgbd_people_tracking_manager'  # multi_sensor.launch's default manager name


class InManagerPlayer:
    """The bag played from inside the nodelet manager (tooling's manager_with_player), as a camera
    driver nodelet in the manager would feed the graph: the launch loads its nodelets into it."""

    def __init__(self, ros, bag, topics, rate, work_dir):
        self.start_file, self.done_file = Path(work_dir) / 'play.start', Path(work_dir) / 'play.done'
        for marker in (self.start_file, self.done_file):
            marker.unlink(missing_ok=True)
        self.process = ros.start('manager', ['rosrun', PACKAGE, 'manager_with_player', str(bag), '--rate', str(rate),
                                             '--start-file', str(self.start_file), '--done-file', str(self.done_file),
                                             '--topics', *topics, f'__name:={MANAGER}', '_num_worker_threads:=4'])

    def play(self, timeout=600.0):
        self.start_file.touch()
        deadline = time.monotonic() + timeout
        while not self.done_file.is_file():
            if not self.process.running():
                raise RuntimeError(f'manager_with_player exited; log {self.process.log_path}:\n'
                                   f'{self.process.log_tail()}')
            if time.monotonic() > deadline:
                raise RuntimeError(f'manager_with_player did not play the bag within {timeout:.0f} s')
            time.sleep(0.1)


def run_scenario(scenario, work_dir, cameras, hosts=None, use_nodelets=True, rate=1.0, extra_args=None,
                 during_play=None, drain_seconds=2.0, record_topics=RECORDED_TOPICS, master_port=None,
                 graph_env=None, probes=(), extra_input_topics=(), player_in_manager=False):
    """Play a RenderedScenario through the graph and record its output (see module doc).

    during_play(ros, notes) runs in a thread while the bag plays (e.g. to kill a module); whatever it
    puts in `notes` comes back in ScenarioRun.notes, an exception it raises is raised here.
    graph_env: more environment for the launched graph. probes: (name, argv) processes started on the
    master's host before the bag plays and stopped (SIGINT) after it. extra_input_topics: played too.
    player_in_manager: the bag played inside the (one-host) nodelet manager instead of by rosbag play.
    """
    work_dir = Path(work_dir)
    depth_images = str((extra_args or {}).get('depth_images', 'false')).lower() == 'true'
    output_bag = work_dir / 'output.bag'
    started = time.monotonic()
    notes, failures = {}, []
    topics = input_topics(cameras, depth_images) + list(extra_input_topics)
    if player_in_manager and (hosts is not None or not use_nodelets):
        raise ValueError('player_in_manager: one host, nodelets')
    with RosSession(work_dir, hosts=hosts, master_port=master_port) as ros:
        in_manager = InManagerPlayer(ros, scenario.bag, topics, rate, work_dir) if player_in_manager else None
        if in_manager:
            extra_args = dict(extra_args or {}, start_manager='false')
        launches = launch_graph(ros, cameras, hosts, use_nodelets, extra_args, graph_env)
        if in_manager:
            launches.append(in_manager.process)
        ros.wait_for_subscriptions(subscribed_when_ready(cameras, depth_images=depth_images), watch=launches)
        ros.record('recorder', list(record_topics), output_bag)
        ros.wait_for_subscriptions(list(record_topics), timeout=30.0, watch=launches)
        running_probes = [ros.start(name, argv) for name, argv in probes]
        if running_probes:
            time.sleep(1.5)  # they register and subscribe (rospy) before the first frame
        player = None if in_manager else ros.start_player(scenario.bag, rate=rate, topics=topics)
        worker = None
        if during_play is not None:
            def guarded():
                try:
                    during_play(ros, notes)
                except Exception as err:  # re-raised below, in the caller's thread
                    failures.append(err)
            worker = threading.Thread(target=guarded, daemon=True)
            worker.start()
        if in_manager:
            in_manager.play()
        else:
            ros.wait_player(player)
        if worker is not None:
            worker.join(timeout=60.0)
        time.sleep(drain_seconds)  # the last frames leave the pipeline
        for probe in running_probes:
            probe.stop(timeout=10.0)
        ros.stop_recorders()
    if failures:
        raise failures[0]
    result = ScenarioRun(output_bag, work_dir / 'logs', time.monotonic() - started, notes=notes)
    result.run = read_recorded_run(output_bag)
    return result
