#!/usr/bin/env python3
"""rostest: the real Kinect frame five_people.pcd, made into a bag and played with `rosbag play`
through the running graph, must come out of /detector/output as five people in the fixed frame.

With ~depth_images true the bag carries the registered depth image and its camera_info instead
of the cloud (pcd_to_bag --depth-images), and nothing may read a cloud: the voxels come from the
images. Skips, naming the file, when ../shared/data/five_people.pcd is absent.
"""
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rosgraph
import rospy
import rostest
from rgbd_people_tracking.msg import DetectionArray

from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
GROUND = '-0.0103586,0.997011,0.0765573,-1.26614'
# Distances from the sensor of the five people PCL's reference run finds (shared/data/README.md).
REFERENCE_CENTRES = [(-0.924, 0.202, 2.166), (-0.597, 0.225, 2.416), (0.470, 0.201, 2.644),
                     (0.123, 0.157, 2.883), (0.758, 0.231, 1.928)]
FRAMES = 20


def shared_data(name):
    here = os.path.dirname(os.path.realpath(__file__))
    folder = os.environ.get('RGBD_PT_SHARED_DATA') or os.path.join(here, '..', '..', '..', 'shared', 'data')
    return os.path.join(folder, name)


class FivePeopleDetection(unittest.TestCase):
    def setUp(self):
        self.pcd = shared_data('five_people.pcd')
        if not os.path.exists(self.pcd):
            self.skipTest(f'needs {os.path.normpath(self.pcd)}')
        self.depth_images = rospy.get_param('~depth_images', False)
        self.arrays = []
        rospy.Subscriber('/detector/output', DetectionArray, self.arrays.append, queue_size=100)

    def test_five_people_in_fixed_frame(self):
        with tempfile.TemporaryDirectory() as tmp:
            bag = os.path.join(tmp, 'five_people.bag')
            subprocess.run(['rosrun', PKG, 'pcd_to_bag', self.pcd, bag, '--ground', GROUND,
                            '--frames', str(FRAMES), '--rate', '5'] +
                           (['--depth-images'] if self.depth_images else []), check=True)
            inputs = (['/camera/depth_registered/image_raw', '/camera/depth_registered/camera_info']
                      if self.depth_images else ['/camera/depth_registered/points'])
            wait_for_graph(subscribed=inputs + ['/camera/voxel_grid/output', '/camera/rgb/image_color'])
            if self.depth_images:
                _, subscribers, _ = rosgraph.Master('/five_people_detection_test').getSystemState()
                readers = [nodes for topic, nodes in subscribers if topic == '/camera/depth_registered/points']
                self.assertFalse(readers and readers[0], f'the depth-image graph reads a cloud: {readers}')
            time.sleep(1.0)
            subprocess.run(['rosbag', 'play', '--clock', '--quiet', bag], check=True)
            deadline = time.time() + 10.0
            while len(self.arrays) < FRAMES and time.time() < deadline:
                time.sleep(0.2)

        self.assertGreaterEqual(len(self.arrays), FRAMES * 0.8,
                                f'only {len(self.arrays)} of {FRAMES} frames reached /detector/output')
        expected = sorted(math.dist((0, 0, 0), c) for c in REFERENCE_CENTRES)
        for array in self.arrays:
            self.assertEqual(array.header.frame_id, 'odom')
            self.assertEqual(array.sensor_frame, 'camera_rgb_optical_frame')
            self.assertEqual(len(array.detections), 5, [d.distance for d in array.detections])
            for d in array.detections:
                self.assertAlmostEqual(d.bottom.z, 0.0, delta=0.05)  # the floor, via tf
                self.assertTrue(1.5 < d.height < 2.0, d.height)
                self.assertEqual(len(d.color_histogram), d.histogram_bins_per_channel ** 3)
            found = sorted(d.distance for d in array.detections)
            for f, e in zip(found, expected):
                self.assertAlmostEqual(f, e, delta=0.15)


if __name__ == '__main__':
    rospy.init_node('five_people_detection_test')
    rostest.rosrun(PKG, 'five_people_detection', FivePeopleDetection, sys.argv)
