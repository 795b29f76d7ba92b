#!/usr/bin/env python3
"""rostest: a rendered scenario played with `rosbag play` through the running graph (detection
module + tracker) gives the same tracks as the deterministic offline run (`track_bag`) on the same
bag: both run the same frame pipeline (frame_pipeline.h), so the tracks file the live graph gives
(record_tracks, Python's writer) and track_bag's (C++'s writer) are the same bytes, row for row.

A frame the live graph drops (a queue overflowing on a machine busy with other work) changes the
tracker's state from then on, so the rows are compared exactly up to the first frame the live
tracker did not process, and the scores of the whole runs within ~max_mota_gap.

Parameters: ~scenario (built-in name, default ci_short), ~min_mota (default 0.5),
~max_mota_gap (live vs offline when a frame was dropped, default 0.01), ~rate (of rosbag play,
default 0.5: on sim time the result does not depend on it, and half speed leaves room for a CI
machine busy with other work).
"""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from rgbd_people_tracking_tooling.harness import clear_mot, mot_files
from rgbd_people_tracking_tooling.harness.evaluate import FrameIndex, tracks_from_messages
from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
from rgbd_people_tracking.msg import DetectionArray, TrackArray

from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'


def evaluate(scenario, tracks):
    return clear_mot.evaluate_sequence(mot_files.read_ground_truth(scenario.ground_truth), tracks,
                                       name=scenario.name,
                                       frames=[f.frame for f in mot_files.read_frames_file(scenario.frames)])


class ScenarioTracking(unittest.TestCase):
    def setUp(self):
        self.scenario = rendered_scenario(rospy.get_param('~scenario', 'ci_short'))
        self.detections, self.tracks = [], []
        rospy.Subscriber('/detector/output', DetectionArray, self.detections.append, queue_size=100)
        rospy.Subscriber('/tracker/results', TrackArray, self.tracks.append, queue_size=100)

    def test_live_run_tracks_like_offline_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            wait_for_graph(subscribed=['/camera/depth_registered/points', '/camera/voxel_grid/output',
                                       '/detector/output'],
                           published=['/tracker/results'])
            time.sleep(1.0)
            # The recorder node writes the live tracks file as a user would get it from tracking.launch.
            recorded_file = os.path.join(tmp, 'live.tracks.txt')
            recorder = subprocess.Popen(['rosrun', PKG, 'record_tracks', f'_frames_file:={self.scenario.frames}',
                                         f'_tracks_file:={recorded_file}', '__name:=record_tracks_under_test'])
            # Subscribed before the bag plays (a fixed wait was too short on a busy machine).
            wait_for_graph(subscribed_by=[('/tracker/results', '/record_tracks_under_test')])
            time.sleep(0.5)  # its connection to the tracker
            rate = str(rospy.get_param('~rate', 0.5))
            # --delay: the graph's subscribers connect to the player's topics before the first frame (with
            # rosbag's 0.2 s a CI run lost the first RGB image, and with it the frame every row is compared from).
            subprocess.run(['rosbag', 'play', '--clock', '--quiet', '--delay', '1.0', '--rate', rate,
                            str(self.scenario.bag)], check=True)
            time.sleep(2.0)  # the last frames leave the pipeline
            recorder.send_signal(signal.SIGINT)
            self.assertEqual(recorder.wait(timeout=30), 0, 'record_tracks exit status')
            received = tracks_from_messages([(m.header.stamp.to_nsec(), m) for m in self.tracks], self.scenario.frames)
            expected_file = os.path.join(tmp, 'received.tracks.txt')
            mot_files.write_mot_file(expected_file, received.rows)
            self.assertGreater(len(received.rows), 0)
            self.assertEqual(mot_files.read_tracks(recorded_file), mot_files.read_tracks(expected_file),
                             'record_tracks wrote other rows than the tracker published')
            live = evaluate(self.scenario, received.rows)

            offline_file = os.path.join(tmp, 'offline.tracks.txt')
            subprocess.run(['rosrun', PKG, 'track_bag', str(self.scenario.bag), '--out', offline_file, '--quiet'],
                           check=True)
            offline = evaluate(self.scenario, mot_files.read_tracks(offline_file))
            with open(recorded_file) as live_file, open(offline_file) as offline_text:
                live_lines, offline_lines = live_file.read().splitlines(), offline_text.read().splitlines()

        frames = len(mot_files.read_frames_file(self.scenario.frames))
        self.assertGreater(len(self.detections), 0.9 * frames, 'detector output frames')
        for array in self.detections:
            self.assertEqual(array.header.frame_id, 'odom')
            for d in array.detections:
                self.assertAlmostEqual(d.bottom.z, 0.0, delta=0.05)
        self.assertGreater(len(self.tracks), 0.9 * frames, 'tracker output frames')
        # The frames the live tracker processed (it publishes once per processed frame, by its stamp).
        index = FrameIndex.from_file(self.scenario.frames)
        live_frames = {index.frame_of(ns, m.header.stamp.to_nsec()) for m in self.tracks for ns in index.namespaces}
        all_frames = [f.frame for f in mot_files.read_frames_file(self.scenario.frames)]
        dropped = [f for f in all_frames if f not in live_frames]
        first_dropped = min(dropped) if dropped else max(all_frames) + 1

        def before(lines):
            return [line for line in lines if int(line.split(',')[0]) < first_dropped]
        print(f'live graph dropped {len(dropped)} of {len(all_frames)} frames'
              + (f' (first: {first_dropped}); rows compared exactly before it' if dropped else ''))
        self.assertGreater(len(before(offline_lines)), 0, 'no offline row to compare')
        self.assertEqual(before(live_lines), before(offline_lines),
                         'the live graph and track_bag wrote different rows for the same frames')
        if not dropped:
            self.assertEqual(live_lines, offline_lines)
        scores = (f'live MOTA {live.mota:.3f} MOTP {live.motp:.3f} IDSW {live.num_switches}; '
                  f'offline MOTA {offline.mota:.3f} MOTP {offline.motp:.3f} IDSW {offline.num_switches}')
        print(scores)
        self.assertGreaterEqual(offline.mota, rospy.get_param('~min_mota', 0.5), scores)
        self.assertLessEqual(abs(live.mota - offline.mota), rospy.get_param('~max_mota_gap', 0.01),
                             f'live MOTA {live.mota:.3f} vs offline {offline.mota:.3f}')


if __name__ == '__main__':
    rospy.init_node('scenario_tracking_test')
    rostest.rosrun(PKG, 'scenario_tracking', ScenarioTracking, sys.argv)
