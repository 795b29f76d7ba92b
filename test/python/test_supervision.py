"""Supervision: the ci_short scenario plays through tracking.launch with `rosbag play`; while it plays
the nodelet manager (nodelets) or the tracker and detector processes (nodes) are killed with
SIGKILL, as a crash. roslaunch respawns them, nodelet_loader loads the nodelets into the new
manager, and within 5 s tracks come out of /tracker/results again, with ids above every id from
before (a follower never jumps to someone else); /diagnostics goes silent with the tracker, then
says it restarted (when, after how long, what was lost), and the sensor is OK again.

A restarted roscore, which forgets every running node, is reported by the tracker (last test).

The bag plays at RATE so that its 2 s last long enough for the kill and the recovery on the wall
clock, which is what the 5 s are measured on.
"""
import json
import os
import signal
import sys
import time
from pathlib import Path

import pytest

from ros_graph_support import require_ros_graph

RATE = 0.2                 # ci_short's 2 s play for 10 s
RECOVERY_SECONDS = 5.0     # the bound: kill -> tracks again
KILLED = {True: ['/rgbd_people_tracking_manager'], False: ['/tracker', '/camera/people_detector']}
PROBE = Path(__file__).with_name('supervision_probe.py')
OK, WARN = 0, 1


def read_records(path):
    try:
        lines = Path(path).read_text().splitlines()
    except FileNotFoundError:
        return []
    return [json.loads(line) for line in lines if line.endswith('}')]


def wait_for(path, condition, timeout, what, logs):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = [r for r in read_records(path) if condition(r)]
        if found:
            return found[0]
        time.sleep(0.1)
    last = read_records(path)[-3:]
    raise AssertionError(f'{what} within {timeout:.0f} s (last records, with the sim clock: {last}; logs in {logs})')


def run_with_kill(tmp_path, use_nodelets):
    require_ros_graph()
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    scenario = rendered_scenario('ci_short')
    records = tmp_path / 'probe.jsonl'
    with RosSession(tmp_path) as ros:
        logs = ros.processes.log_dir
        graph = ros.launch('graph', 'tracking.launch', {'use_nodelets': str(use_nodelets).lower(),
                                                        'use_sim_time': 'true', 'output': 'screen',
                                                        'respawn_delay': '0.5'})
        ros.wait_for_subscriptions(['/detector/output', '/camera/voxel_grid/output', '/camera/depth_registered/points',
                                    '/camera/rgb/image_color'], watch=[graph])
        ros.start('probe', [sys.executable, str(PROBE), str(records)])
        ros.wait_for_subscriptions(['/tracker/results', '/diagnostics'], timeout=30.0, watch=[graph])
        ros.start_player(scenario.bag, rate=RATE)
        before = wait_for(records, lambda r: r.get('tracks'), 30.0, 'no tracks before the kill', logs)
        time.sleep(1.0)  # a few frames tracked
        pids = {node: ros.node_pid(node) for node in KILLED[use_nodelets]}
        killed_at = time.time()
        for pid in pids.values():
            os.kill(pid, signal.SIGKILL)
        after = wait_for(records, lambda r: r['wall'] > killed_at and r.get('tracks') and
                         min(r['tracks']) > max_id_before(records, killed_at), 15.0,
                         'no new tracks after the kill', logs)
        recovered_in = after['wall'] - killed_at
        # The diagnostics' way back: tracker WARN "restarted", the sensor waiting, then OK.
        wait_for(records, lambda r: r['wall'] > after['wall'] and
                 any(h.endswith('rgb_optical_frame') and level == OK for h, level, _ in r.get('status', [])),
                 10.0, 'the sensor never OK again on /diagnostics', logs)
        respawned = {node: ros.node_pid(node) for node in KILLED[use_nodelets]}
        assert graph.running(), f'roslaunch exited (logs in {logs})'
        seen = read_records(records)  # before the bag ends and the sensor goes quiet for good
    return before, after, recovered_in, killed_at, seen, pids, respawned, logs


def max_id_before(records_path, killed_at):
    ids = [i for r in read_records(records_path) if r['wall'] < killed_at for i in r.get('tracks') or []]
    return max(ids) if ids else 0


@pytest.mark.parametrize('use_nodelets', [True, False], ids=['nodelets', 'nodes'])
def test_killed_pipeline_tracks_again_within_5_s_with_new_ids(tmp_path, use_nodelets):
    before, after, recovered_in, killed_at, records, pids, respawned, logs = run_with_kill(tmp_path, use_nodelets)
    assert all(respawned[node] != pids[node] for node in pids), f'not respawned: {pids} -> {respawned}'
    print(f'{"nodelets" if use_nodelets else "nodes"}: tracks again {recovered_in:.2f} s after the kill')
    assert recovered_in <= RECOVERY_SECONDS, f'tracks again only {recovered_in:.2f} s after the kill (logs in {logs})'

    ids_before = {i for r in records if r['wall'] < killed_at for i in r.get('tracks') or []}
    ids_after = {i for r in records if r['wall'] > after['wall'] - 1e-6 for i in r.get('tracks') or []}
    assert ids_before and ids_after and min(ids_after) > max(ids_before), (ids_before, ids_after)

    statuses = [(r['wall'], h, level, message) for r in records for h, level, message in r.get('status', [])]
    restarted = [s for s in statuses if s[0] > killed_at and s[1] == '/tracker' and s[2] == WARN]
    assert restarted, f'/diagnostics never said the tracker restarted: {sorted({s[3] for s in statuses})}'
    assert 'restarted at' in restarted[0][3] and f'ids continue from {max(ids_before) + 1}' in restarted[0][3], \
        restarted[0][3]
    # The sensor is listed again at once ("waiting for detections" until its first frame, if the first
    # report comes before it) and ends OK (run_with_kill waited for that).
    camera = [(level, message) for wall, h, level, message in statuses
              if wall > killed_at and h == 'camera_rgb_optical_frame']
    assert camera and camera[-1][0] == OK and all(level in (OK, WARN) for level, _ in camera), camera
    # The tracker's own reports (the voxel filter and detector publish theirs on /diagnostics too, and in
    # nodes mode the voxel filter's process lives on).
    from_tracker = [r['wall'] for r in records
                    if any(h == '/tracker' or h.endswith('rgb_optical_frame') for h, _, _ in r.get('status', []))]
    silent = max(b - a for a, b in zip(from_tracker, from_tracker[1:]))
    assert silent > 1.5, f'the tracker\'s /diagnostics went on as if nothing happened (largest gap {silent:.1f} s)'


def test_a_restarted_roscore_is_reported_not_silent(tmp_path):
    """A new roscore knows none of the running nodes; nothing new can reach them. The tracker notices
    the master's /run_id change and says so on /diagnostics (ERROR, to the subscribers connected
    before) and in its log."""
    require_ros_graph()
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    records = tmp_path / 'probe.jsonl'
    with RosSession(tmp_path) as ros:
        graph = ros.launch('graph', 'tracker.launch', {'use_nodelets': 'false', 'output': 'screen'})
        ros.wait_for_subscriptions(['/detector/output'], watch=[graph])
        ros.start('probe', [sys.executable, str(PROBE), str(records)])
        wait_for(records, lambda r: any(h == '/tracker' and level == OK for h, level, _ in r.get('status', [])),
                 30.0, 'no tracker status before the restart', ros.processes.log_dir)
        ros.master.stop(timeout=10.0)
        ros._start_master()  # same port, a new run_id
        restarted = wait_for(records, lambda r: any(h == '/tracker' and level == 2 and 'was restarted' in message
                                                    for h, level, message in r.get('status', [])),
                             15.0, 'the master restart was never reported on /diagnostics', ros.processes.log_dir)
        assert graph.running()
    message = next(m for h, _, m in restarted['status'] if h == '/tracker')
    assert ros.master_uri in message and 'Restart the launch' in message, message
    assert 'was restarted' in (ros.processes.log_dir / 'graph.log').read_text(errors='replace')
