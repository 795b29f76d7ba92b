"""`make demo` / `rosrun rgbd_people_tracking demo`: the whole tracking pipeline on a built-in scenario.

1. renders the scenario (once; reused while unchanged),
2. plays it with `rosbag play` through the live graph (tracking.launch: one nodelet manager with the
   voxel filter, detector and tracker; rviz too when there is a display), listening to /tracker/results,
3. runs the same detector and tracker offline over the bag (`track_bag`, deterministic),
4. prints the CLEAR MOT table of both runs and writes pictures (top-view trajectories, per-frame
   errors, annotated frames) into $RGBD_PT_ARTIFACTS/demo (default ./artifacts/demo).

    demo [--scenario NAME] [--frames N] [--no-rviz]
"""
import argparse
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

PKG = 'rgbd_people_tracking'


def _step(number, text):
    print(f'\n[{number}/4] {text}', flush=True)


def _stop(process, timeout=20):
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def _listen_while_playing(bag, timeout=60.0):
    """Plays `bag` once the graph is up and returns the (stamp ns, TrackArray) pairs it produced."""
    import rosgraph
    import rospy
    from rgbd_people_tracking.msg import TrackArray

    deadline = time.time() + timeout
    while not rosgraph.is_master_online():
        if time.time() > deadline:
            raise RuntimeError('no ROS master came up (see roslaunch.log)')
        time.sleep(0.2)
    rospy.init_node('demo', anonymous=True, disable_signals=True)
    received = []
    rospy.Subscriber('/tracker/results', TrackArray, lambda m: received.append((m.header.stamp.to_nsec(), m)),
                     queue_size=100)
    master = rosgraph.Master('/demo')
    while True:  # the voxel filter, the detector and the tracker are up
        publishers, subscribers, _ = master.getSystemState()
        subscribed = {topic for topic, nodes in subscribers if nodes}
        if {'/camera/depth_registered/points', '/detector/output'} <= subscribed and \
                any(topic == '/tracker/results' and nodes for topic, nodes in publishers):
            break
        if time.time() > deadline:
            raise RuntimeError('the tracking graph did not come up (see roslaunch.log)')
        time.sleep(0.2)
    time.sleep(1.0)
    print(f'  playing {os.path.basename(str(bag))} ...', flush=True)
    subprocess.run(['rosbag', 'play', '--quiet', '--clock', str(bag)], check=True)  # no status line per message
    time.sleep(2.0)  # the last frames leave the pipeline
    rospy.signal_shutdown('demo done')
    return received


def main(argv=None):
    parser = argparse.ArgumentParser(prog='demo', description=__doc__.split('\n')[0])
    parser.add_argument('--scenario', default='complex', help='built-in scenario (default %(default)s)')
    parser.add_argument('--frames', type=int, default=300, help='frames to render and play (default %(default)s)')
    parser.add_argument('--no-rviz', action='store_true', help='do not open rviz even with a display')
    args = parser.parse_args(argv)

    from .harness import evaluate, mot_files
    from .harness.scenario_cache import rendered_scenario

    out = Path(os.environ.get('RGBD_PT_ARTIFACTS', 'artifacts')) / 'demo'
    out.mkdir(parents=True, exist_ok=True)
    _step(1, f'scenario {args.scenario} ({args.frames} frames)')
    scenario = rendered_scenario(args.scenario, frames=args.frames, progress=True)
    print(f'    {scenario.bag}')

    rviz = bool(os.environ.get('DISPLAY')) and not args.no_rviz
    _step(2, 'live run: rosbag play through tracking.launch (nodelets in one manager)'
          + (', with rviz' if rviz else ''))
    live_tracks = out / f'{scenario.name}_live.tracks.txt'
    log = open(out / 'roslaunch.log', 'w')
    graph = subprocess.Popen(['roslaunch', PKG, 'tracking.launch', 'use_sim_time:=true',
                              f'rviz:={str(rviz).lower()}'], stdout=log, stderr=subprocess.STDOUT)
    try:
        received = _listen_while_playing(scenario.bag)
    finally:
        _stop(graph)
        log.close()
    conversion = evaluate.tracks_from_messages(received, scenario.frames)
    mot_files.write_mot_file(live_tracks, conversion.rows)
    print(f'    {conversion.summary()}')

    _step(3, 'offline run: track_bag (the same detector and tracker code, frame by frame)')
    offline_tracks = out / f'{scenario.name}.tracks.txt'
    subprocess.run(['rosrun', PKG, 'track_bag', str(scenario.bag), '--out', str(offline_tracks)], check=True)

    _step(4, 'CLEAR MOT (MOTP and MOTA in %, FP and FN in % of ground truth)')
    codes = []
    for run, tracks in (('live', live_tracks), ('offline', offline_tracks)):
        print(f'\n{run} run:')
        codes.append(evaluate.main([str(scenario.ground_truth), str(tracks), '--name', f'{scenario.name}_{run}',
                                    '--frames', str(scenario.frames), '--images', str(scenario.bag),
                                    '--out', str(out / run)]))
    print(f'\nPictures and metrics: {out}/')
    return max(codes)


if __name__ == '__main__':
    sys.exit(main())
