#!/usr/bin/env python3
"""rostest: the person follower drives the simulated base after a rendered person, through the real
voxel filter, detector and tracker, with the synthetic sensor rendering every frame from the robot's
pose (issue 6, closed-loop test).

Records the follower's status with the odometry, the tracker's results and the true people, then
checks issues 6 and 13's criteria: the target kept between ~band metres of the robot's centre and within
~half_fov_deg of the camera's axis (the scenario's first sensor, on the front of the base) for at least
~min_fraction of the time it is there, the followed track never on another person, the robot
standing still within ~max_stop_delay s of the target vanishing. Writes a top-view plot and the
recording to $RGBD_PT_ARTIFACTS (default: the package's artifacts/ folder).

Parameters: ~target_person (scenario id, default 1), ~band ([0.8, 1.5]), ~half_fov_deg (28.5),
~min_fraction (0.9), ~max_stop_delay (0.5), ~identity_max_error (m, 0.5), ~timeout (wall s, 240),
~sensor (synthetic sensor node name, /synthetic_sensor), ~follower (/person_follower).
"""
import json
import os
import pathlib
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from rgbd_people_tracking_tooling.harness.scenario import load_scenario
from rgbd_people_tracking_tooling.simulation.closed_loop_record import ClosedLoopRecording, PositionsAt, StatusSample
from rgbd_people_tracking_tooling.simulation.follow_metrics import evaluate_following, plot_top_view
from rgbd_people_tracking.follower.geometry import yaw_from_quaternion
from rgbd_people_tracking.msg import TrackArray

PKG = 'rgbd_people_tracking'
NAME = 'follower_closed_loop'


def artefact_dir():
    folder = os.environ.get('RGBD_PT_ARTIFACTS') or str(pathlib.Path(rospkg.RosPack().get_path(PKG)) / 'artifacts')
    path = pathlib.Path(folder)
    path.mkdir(parents=True, exist_ok=True)
    return path


def positions(message):
    return PositionsAt(message.header.stamp.to_sec(), {t.id: (t.position.x, t.position.y) for t in message.tracks})


class FollowerClosedLoop(unittest.TestCase):
    def setUp(self):
        self.recording = ClosedLoopRecording(int(rospy.get_param('~target_person', 1)))
        self._lock = threading.Lock()
        self._odom = None
        self._summary = None
        sensor = rospy.get_param('~sensor', '/synthetic_sensor')
        self._sensor = sensor
        follower = rospy.get_param('~follower', '/person_follower')
        self._subs = [
            rospy.Subscriber('/odom', Odometry, self._on_odom, queue_size=20),
            rospy.Subscriber(f'{follower}/status', String, self._on_status, queue_size=50),
            rospy.Subscriber('/tracker/results', TrackArray, self._on_tracks, queue_size=50),
            rospy.Subscriber(f'{sensor}/people', TrackArray, self._on_truth, queue_size=50),
            rospy.Subscriber(f'{sensor}/summary', String, self._on_summary, queue_size=1),
        ]

    def _on_odom(self, message):
        self._odom = message

    def _on_status(self, message):
        odom = self._odom
        if odom is None:
            return
        status = json.loads(message.data)
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        sample = StatusSample(rospy.get_time(), p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w),
                              odom.twist.twist.linear.x, odom.twist.twist.angular.z, status['target_id'],
                              status['reason'])
        with self._lock:
            self.recording.status.append(sample)

    def _on_tracks(self, message):
        with self._lock:
            self.recording.tracks.append(positions(message))

    def _on_truth(self, message):
        with self._lock:
            self.recording.truth.append(positions(message))

    def _on_summary(self, message):
        self._summary = json.loads(message.data)

    def test_follows_the_target_and_stops_when_it_vanishes(self):
        wall_start = time.monotonic()
        deadline = wall_start + float(rospy.get_param('~timeout', 240.0))
        while self._summary is None and not rospy.is_shutdown():
            self.assertLess(time.monotonic(), deadline, 'the synthetic sensor did not finish the scenario')
            time.sleep(0.2)
        if 'error' in self._summary:
            self.fail(f"the synthetic sensor failed: {self._summary['error']}")
        time.sleep(0.5)  # the last status messages
        with self._lock:
            recording = self.recording
            recording.meta = dict(self._summary, test_wall_seconds=round(time.monotonic() - wall_start, 1))
        summary = recording.meta

        band = tuple(rospy.get_param('~band', [0.8, 1.5]))
        half_fov = float(rospy.get_param('~half_fov_deg', 28.5))
        samples = recording.follow_samples()
        leave_time = recording.leave_time()
        camera = load_scenario(rospy.get_param(f'{self._sensor}/scenario')).sensors[0].mount
        report = evaluate_following(samples, band=band, half_fov_deg=half_fov, leave_time=leave_time,
                                    camera_xy=camera[:2])
        identity = recording.check_identity(float(rospy.get_param('~identity_max_error', 0.5)))
        reasons = sorted({s.reason for s in samples})
        text = (f'{report.summary()}\n{identity.summary()}\nreasons seen: {reasons}\n'
                f'sensor: {json.dumps(summary, sort_keys=True)}')
        print(text)

        out = artefact_dir()
        (out / f'{NAME}.json').write_text(recording.to_json())
        (out / f'{NAME}.txt').write_text(text + '\n')
        plot_top_view(out / f'{NAME}.png', samples, recording.people_paths(),
                      title=f"follower closed loop ({summary['scenario']}): in band and view "
                            f"{100 * report.fraction_in_band_and_view:.0f} %, stop "
                            f"{'n/a' if report.stop_delay is None else f'{report.stop_delay:.2f} s'}",
                      target_id=recording.target_person)
        print(f'plot: {out / NAME}.png')

        self.assertLessEqual(summary['timeouts'], 0.02 * summary['frames'],
                             'frames the tracker did not answer in time\n' + text)
        self.assertIsNotNone(leave_time, 'the target should vanish during the scenario\n' + text)
        self.assertGreaterEqual(report.fraction_in_band_and_view, float(rospy.get_param('~min_fraction', 0.9)),
                                text)
        self.assertEqual(len(report.followed_ids), 1, 'the follower changed its target\n' + text)
        self.assertEqual(identity.taken_by, (), 'the followed track went over to someone else\n' + text)
        self.assertGreater(identity.fraction_on_target, 0.9, text)
        self.assertIsNotNone(report.stop_delay, 'the robot did not stop after the target vanished\n' + text)
        self.assertLessEqual(report.stop_delay, float(rospy.get_param('~max_stop_delay', 0.5)), text)


if __name__ == '__main__':
    rospy.init_node('follower_closed_loop_test')
    rostest.rosrun(PKG, NAME, FollowerClosedLoop, sys.argv)
