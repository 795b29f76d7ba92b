"""Faults in a multi-sensor graph: cam1's detection module is killed (SIGKILL, as a crash) while the
three_sensors scenario plays. The tracker must go on with cam2 and cam3, report cam1 STALE on
/diagnostics, and take cam1 back when roslaunch respawns its module.

The graph runs as nodes (use_nodelets:=false) so that one module can die alone; respawn_delay keeps
cam1 down long enough (2.5 s) to outlast the tracker's sensor_timeout (1 s) plus its 1 s report period.
"""
import os
import signal
import time

from ros_graph_support import CAMERAS, require_ros_graph, three_sensors

from rgbd_people_tracking_tooling.architecture.graph_runs import run_scenario

RATE = 0.25            # the 3 s scenario lasts 12 s: time for the outage and the recovery
KILL_AFTER = 3.5       # wall s after the player starts (it waits 1 s before playing)
RESPAWN_DELAY = 2.5
KILLED = ['/cam1/people_detector', '/cam1/voxel_grid']
FRAME_PERIOD = 1.0 / 30.0


def kill_cam1_module(ros, notes):
    time.sleep(KILL_AFTER)
    notes['killed'] = {node: ros.node_pid(node) for node in KILLED}
    for pid in notes['killed'].values():
        os.kill(pid, signal.SIGKILL)
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline:
        try:
            pid = ros.node_pid(KILLED[0])
        except (LookupError, OSError):
            pid = None  # not registered again yet
        if pid is not None and pid != notes['killed'][KILLED[0]]:
            notes['respawned_pid'] = pid
            return
        time.sleep(0.3)


def largest_gap(stamps_ns):
    """(start, end) in ns of the longest interval between consecutive stamps."""
    pairs = list(zip(stamps_ns, stamps_ns[1:]))
    return max(pairs, key=lambda p: p[1] - p[0])


def test_tracker_survives_a_killed_module_and_takes_it_back(tmp_path):
    require_ros_graph()
    scenario = three_sensors()
    result = run_scenario(scenario, tmp_path, CAMERAS, use_nodelets=False, rate=RATE,
                          extra_args={'respawn': 'true', 'respawn_delay': str(RESPAWN_DELAY)},
                          during_play=kill_cam1_module, drain_seconds=1.0)
    run, notes = result.run, result.notes
    logs = f'(logs in {result.log_dir})'
    assert 'respawned_pid' in notes, f'/cam1/people_detector did not come back after the kill {logs}'

    cam1 = sorted(a.stamp_ns for a in run.detections['cam1_rgb_optical_frame'])
    gap_start, gap_end = largest_gap(cam1)
    gap_seconds = (gap_end - gap_start) * 1e-9
    assert gap_seconds > 0.5 * RESPAWN_DELAY * RATE, f'cam1 never stopped (largest gap {gap_seconds:.2f} s) {logs}'
    after = [s for s in cam1 if s > gap_end]
    assert len(after) >= 10, f'only {len(after)} cam1 frames after the respawn {logs}'

    # The others went on, detected and tracked, while cam1 was down.
    expected = gap_seconds / FRAME_PERIOD
    for camera in ('cam2', 'cam3'):
        during = [a for a in run.detections[f'{camera}_rgb_optical_frame'] if gap_start < a.stamp_ns < gap_end]
        assert len(during) >= 0.8 * expected, f'{camera}: {len(during)} frames while cam1 was down {logs}'
    tracked = [a for a in run.tracks if gap_start < a.stamp_ns < gap_end]
    assert len(tracked) >= 0.8 * 2 * expected, f'tracker: {len(tracked)} frames while cam1 was down {logs}'

    # /diagnostics: cam1 went STALE and came back; the others stayed OK meanwhile.
    cam1_levels = run.diagnostic_levels('cam1_rgb_optical_frame')
    first_stale = cam1_levels.index('STALE') if 'STALE' in cam1_levels else None
    assert first_stale is not None, f'cam1 was never reported STALE: {cam1_levels}'
    assert 'OK' in cam1_levels[:first_stale] and 'OK' in cam1_levels[first_stale:], \
        f'cam1 diagnostics should go OK -> STALE -> OK: {cam1_levels}'
    for camera in ('cam2', 'cam3'):
        during = [s.level for s in run.diagnostics[f'{camera}_rgb_optical_frame']
                  if gap_start < s.received_ns < gap_end]
        assert during and set(during) == {'OK'}, f'{camera} while cam1 was down: {during}'
