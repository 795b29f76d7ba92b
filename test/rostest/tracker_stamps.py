#!/usr/bin/env python3
"""rostest: three people walk in front of one sensor (DetectionArrays straight to the tracker
nodelet, stamped with the wall clock); one frame stamped 1 s late and one stamped 11 days ahead
come in between. Neither may reset the tracker: the ids on /tracker/results stay the same, no new
track starts, no result is stamped with an outlier's stamp, and /rosout names each outlier once. A clock
that really jumps back (twice, the second right after another warning) resets the tracker each time, and each
reset is logged.
/tracker/poses carries, with every result, the confirmed tracks' positions in their order, headed
along their velocity.
"""
import math
import re
import sys
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import PoseArray
from rosgraph_msgs.msg import Log

from rgbd_people_tracking.msg import Detection, DetectionArray, TrackArray

from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
MANAGER = '/rgbd_people_tracking_manager'
SENSOR = 'camera_rgb_optical_frame'
RATE = 15.0                                   # Hz, as a loaded detector delivers
ELEVEN_DAYS = rospy.Duration(11 * 86400)
PEOPLE = [((-1.5, 2.0), (0.4, 0.0)), ((0.0, 3.5), (0.0, 0.3)), ((1.5, 2.5), (-0.3, 0.1))]  # start, m/s


class TrackerStamps(unittest.TestCase):
    def setUp(self):
        self.log, self.results, self.poses = [], [], []
        rospy.Subscriber('/rosout', Log, self.log.append, queue_size=500)
        rospy.Subscriber('/tracker/results', TrackArray, self.results.append, queue_size=100)
        rospy.Subscriber('/tracker/poses', PoseArray, self.poses.append, queue_size=100)
        self.publisher = rospy.Publisher('/detector/output', DetectionArray, queue_size=20)
        wait_for_graph(subscribed=['/detector/output'], published=['/tracker/results'],
                       subscribed_by=[('/tracker/results', rospy.get_name()), ('/tracker/poses', rospy.get_name()),
                                      ('/rosout', rospy.get_name())])
        time.sleep(0.5)
        self.start = time.time()

    def frame(self, stamp, nan=False):
        """The people where they are now (wall clock), stamped `stamp`."""
        t = time.time() - self.start
        array = DetectionArray()
        array.header.stamp, array.header.frame_id, array.sensor_frame = stamp, 'odom', SENSOR
        for (x0, y0), (vx, vy) in PEOPLE:
            d = Detection(sensor_frame=SENSOR, stamp=stamp, height=1.75, distance=3.0, confidence=2.0, evidence=1.5)
            d.bottom.x, d.bottom.y = x0 + vx * t, y0 + vy * t
            array.detections.append(d)
        if nan:
            array.detections[0].bottom.x = math.nan
        return array

    def walk(self, seconds, clock_offset=0.0):
        end = time.time() + seconds
        while time.time() < end:
            self.last_stamp = rospy.Time.now() + rospy.Duration(clock_offset)
            self.publisher.publish(self.frame(self.last_stamp))
            time.sleep(1.0 / RATE)

    def confirmed_ids(self, results):
        return {t.id for r in results for t in r.tracks if t.state != t.NEW}

    def logged(self, *words):
        return [m.msg for m in self.log if all(w in m.msg for w in words)]

    def test_outlier_stamps_keep_the_ids(self):
        self.walk(2.0)
        ids_before = {t.id for t in self.results[-1].tracks} if self.results else set()
        self.assertEqual(len(ids_before), 3, f'expected 3 tracks before the outliers, got {ids_before}')
        self.assertEqual(self.confirmed_ids(self.results[-3:]), ids_before)
        outliers_at = len(self.results)

        outlier_stamps = {self.last_stamp - rospy.Duration(1.0), self.last_stamp + ELEVEN_DAYS}
        self.publisher.publish(self.frame(self.last_stamp - rospy.Duration(1.0)))
        time.sleep(1.0 / RATE)
        self.publisher.publish(self.frame(self.last_stamp + ELEVEN_DAYS))
        time.sleep(1.0 / RATE)
        self.walk(2.0)
        time.sleep(1.0)

        self.assertTrue(rosnode.rosnode_ping(MANAGER, max_count=1), 'the manager died')
        after = self.results[outliers_at:]
        self.assertGreater(len(after), 10, 'too few /tracker/results after the outliers')
        # No output for the outliers: results stamped 1 s back or days ahead look like clock jumps.
        self.assertEqual([r.header.stamp for r in after if r.header.stamp in outlier_stamps], [])
        ids_after = {t.id for r in after for t in r.tracks}
        self.assertEqual(ids_after, ids_before, 'the ids changed after the outlier stamps')
        self.assertEqual({t.id for t in after[-1].tracks if t.state == t.VISIBLE}, ids_before)
        late = self.logged('late_frame', 'a single outlier stamp')
        future = self.logged('future_frame', 'a single outlier stamp')
        self.assertEqual(len(late), 1, f'the 1 s late frame: {late}')
        self.assertEqual(len(future), 1, f'the frame 11 days ahead: {future}')
        self.assertIn(': 1.000 s before', late[0])
        ahead = float(re.search(r'([0-9.]+) s ahead of the clock', future[0]).group(1))
        self.assertAlmostEqual(ahead, 11 * 86400, delta=2.0, msg=future[0])
        self.assertEqual(self.logged('resetting the tracker'), [])
        self.check_poses_follow_the_results()

    def check_poses_follow_the_results(self):
        poses_by_stamp = {p.header.stamp: p for p in self.poses}
        for result in self.results:
            poses = poses_by_stamp.get(result.header.stamp)
            self.assertIsNotNone(poses, f'no /tracker/poses stamped {result.header.stamp.to_sec():.3f}')
            self.assertEqual(poses.header.frame_id, result.header.frame_id)
            confirmed = [t for t in result.tracks if t.state != t.NEW]
            self.assertEqual([(p.position.x, p.position.y) for p in poses.poses],
                             [(t.position.x, t.position.y) for t in confirmed])
            for pose, track in zip(poses.poses, confirmed):
                q = pose.orientation
                self.assertAlmostEqual(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2, 1.0, places=6)
                self.assertAlmostEqual(q.x, 0.0)
                self.assertAlmostEqual(q.y, 0.0)
                if math.hypot(track.velocity.x, track.velocity.y) < 0.1:
                    self.assertAlmostEqual(q.w, 1.0, msg=f'track {track.id} nearly still: identity expected')
                else:
                    self.assertAlmostEqual(self.yaw(q), math.atan2(track.velocity.y, track.velocity.x), places=5)
        # Each person's pose, at the end, points the way that person walks.
        last = poses_by_stamp[self.results[-1].header.stamp].poses
        self.assertEqual(len(last), len(PEOPLE))
        walking_directions = [math.atan2(vy, vx) for _, (vx, vy) in PEOPLE]
        for pose in last:
            closest = min(range(len(PEOPLE)), key=lambda i: math.dist(
                (pose.position.x, pose.position.y), self.true_position(i, self.results[-1].header.stamp)))
            error = abs(math.remainder(self.yaw(pose.orientation) - walking_directions[closest], 2 * math.pi))
            self.assertLess(error, 0.5, f'person {closest} walks at {walking_directions[closest]:.2f} rad, '
                                        f'its pose is headed {self.yaw(pose.orientation):.2f} rad')

    @staticmethod
    def yaw(q):
        return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y ** 2 + q.z ** 2))

    def true_position(self, person, stamp):
        (x0, y0), (vx, vy) = PEOPLE[person]
        t = stamp.to_sec() - self.start
        return x0 + vx * t, y0 + vy * t

    def test_two_clock_jumps_back_reset_twice_and_both_are_logged(self):
        self.walk(1.5)
        ids_first = {t.id for t in self.results[-1].tracks}
        self.walk(1.5, clock_offset=-30.0)
        ids_second = {t.id for t in self.results[-1].tracks}
        self.publisher.publish(self.frame(self.last_stamp, nan=True))  # a warning just before the reset
        time.sleep(1.0 / RATE)
        self.walk(1.5, clock_offset=-60.0)
        ids_third = {t.id for t in self.results[-1].tracks}
        time.sleep(0.5)

        resets = self.logged('(reset)', 'time went backwards', 'resetting the tracker')
        self.assertEqual(len(resets), 2, f'resets logged: {resets}')
        self.assertTrue(self.logged('(invalid_detections)'), 'no message about the NaN detection')
        self.assertEqual(len(ids_first), 3)
        self.assertEqual(len(ids_second), 3)
        self.assertEqual(len(ids_third), 3)
        self.assertLess(max(ids_first), min(ids_second), 'ids must keep increasing across a reset')
        self.assertLess(max(ids_second), min(ids_third), 'ids must keep increasing across a reset')


if __name__ == '__main__':
    rospy.init_node('tracker_stamps_test')
    rostest.rosrun(PKG, 'tracker_stamps', TrackerStamps, sys.argv)
