#!/usr/bin/env python3
"""rostest: with fixed_frame set to the camera's optical frame (z along the view, no floor in it) the
people detector publishes no detections of the five people of five_people.pcd (they would lie on
the image plane), logs an error naming the fixed frame, its angle to the floor and the way out
(fixed_camera:=true), and counts the refused clouds on /diagnostics. Skips, naming the file, when
../shared/data/five_people.pcd is absent.
"""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rgbd_people_tracking.msg import DetectionArray
from rosgraph_msgs.msg import Log

from five_people_detection import GROUND, shared_data
from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
FIXED_FRAME = 'camera_rgb_optical_frame'
CLOUD_TOPIC = '/camera/voxel_grid/output'
FRAMES = 10


class FivePeopleUnlevelFixedFrame(unittest.TestCase):
    def setUp(self):
        self.pcd = shared_data('five_people.pcd')
        if not os.path.exists(self.pcd):
            self.skipTest(f'needs {os.path.normpath(self.pcd)}')
        self.arrays, self.log, self.diagnostics = [], [], []
        rospy.Subscriber('/detector/output', DetectionArray, self.arrays.append, queue_size=100)
        rospy.Subscriber('/rosout', Log, self.log.append, queue_size=500)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.diagnostics.append, queue_size=100)

    def refusals_on_cloud(self):
        counts = [int(v.value) for array in list(self.diagnostics) for status in array.status
                  if status.name.startswith('rgbd_people_tracking: input of ')
                  for v in status.values if v.key == 'refused on ' + CLOUD_TOPIC]
        return max(counts, default=0)

    def test_refused_with_a_clear_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            bag = os.path.join(tmp, 'five_people.bag')
            subprocess.run(['rosrun', PKG, 'pcd_to_bag', self.pcd, bag, '--ground', GROUND,
                            '--frames', str(FRAMES), '--rate', '5'], check=True)
            wait_for_graph(subscribed=['/camera/depth_registered/points', CLOUD_TOPIC, '/camera/rgb/image_color'])
            time.sleep(1.0)
            subprocess.run(['rosbag', 'play', '--clock', '--quiet', bag], check=True)
        errors = []
        deadline = time.time() + 10.0
        while time.time() < deadline and not (errors and self.refusals_on_cloud()):
            time.sleep(0.2)
            errors = [m.msg for m in list(self.log) if m.level >= Log.ERROR and 'has no floor in it' in m.msg]

        self.assertTrue(errors, 'no error about the fixed frame on /rosout')
        self.assertIn(f"'{FIXED_FRAME}'", errors[0])
        self.assertIn('fixed_camera:=true', errors[0])
        self.assertRegex(errors[0], r' (8\d|9\d) deg ')  # the optical z axis is ~90 deg from up
        self.assertEqual(len(self.arrays), 0, 'detections were published in a fixed frame with no floor')
        self.assertGreater(self.refusals_on_cloud(), 0, 'the refused clouds are not counted on /diagnostics')


if __name__ == '__main__':
    rospy.init_node('five_people_unlevel_fixed_frame_test')
    rostest.rosrun(PKG, 'five_people_unlevel_fixed_frame', FivePeopleUnlevelFixedFrame, sys.argv)
