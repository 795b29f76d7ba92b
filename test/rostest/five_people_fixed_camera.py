#!/usr/bin/env python3
"""rostest: a fixed camera (tracking.launch fixed_camera:=true ground:=estimate) on the real Kinect
frame five_people.pcd, played without any tf: the static tf camera_floor -> camera exists, puts the
camera at its true height over the floor (the ground plane of shared/data/README.md, within 0.15 m),
and the five people come out of /tracker/results as five confirmed tracks in camera_floor, each at
its true floor position (within 0.15 m) and of a person's height. Skips, naming the file, when
../shared/data/five_people.pcd is absent.
"""
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from rgbd_people_tracking.msg import DetectionArray, TrackArray

from five_people_detection import GROUND, REFERENCE_CENTRES, shared_data
from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
FLOOR_FRAME = 'camera_floor'
CAMERA_FRAME = 'camera_rgb_optical_frame'
LEAD_IN_FRAMES, FRAMES, RATE = 5, 30, 5.0  # 5 Hz as five_people_detection: room on a busy machine
MIN_FRAMES = 0.8 * FRAMES
TRACK_CONFIRMED = (1, 2)  # Track.VISIBLE, Track.OCCLUDED


def true_floor_point(centre, plane):
    """A person's centre (camera frame) dropped onto the true floor plane."""
    normal, d = np.array(plane[:3]), plane[3]
    norm = np.linalg.norm(normal)
    return np.array(centre) - (normal.dot(centre) + d) / norm ** 2 * normal


def matrix_of(transform):
    q = transform.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    t = transform.translation
    return rotation, np.array([t.x, t.y, t.z])


class FivePeopleFixedCamera(unittest.TestCase):
    def setUp(self):
        self.pcd = shared_data('five_people.pcd')
        if not os.path.exists(self.pcd):
            self.skipTest(f'needs {os.path.normpath(self.pcd)}')
        self.tracks, self.detections = [], []
        rospy.Subscriber('/tracker/results', TrackArray, self.tracks.append, queue_size=100)
        rospy.Subscriber('/detector/output', DetectionArray, self.detections.append, queue_size=100)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

    def test_tracks_on_the_floor_of_a_fixed_camera(self):
        plane = [float(v) for v in GROUND.split(',')]
        true_height = abs(plane[3]) / np.linalg.norm(plane[:3])
        with tempfile.TemporaryDirectory() as tmp:
            bag = os.path.join(tmp, 'five_people.bag')
            subprocess.run(['rosrun', PKG, 'pcd_to_bag', self.pcd, bag, '--ground', GROUND,
                            '--frames', str(LEAD_IN_FRAMES + FRAMES), '--rate', str(RATE)], check=True)
            wait_for_graph(subscribed=['/camera/depth_registered/points', '/camera/voxel_grid/output',
                                       '/detector/output'])
            time.sleep(1.0)
            # A tripod has no robot: the bag's tf (odom -> base_link -> camera) stays out.
            play = ['rosbag', 'play', '--clock', '--quiet', bag, '--topics', '/camera/depth_registered/points',
                    '/camera/rgb/image_color', '/camera/rgb/camera_info']
            # The first frames find the floor (as long as that takes); the rest are the test's.
            lead_in = LEAD_IN_FRAMES / RATE
            subprocess.run(play + ['--duration', str(lead_in)], check=True)
            self.tf_buffer.lookup_transform(FLOOR_FRAME, CAMERA_FRAME, rospy.Time(0), rospy.Duration(60.0))
            del self.tracks[:], self.detections[:]
            subprocess.run(play + ['--start', str(lead_in)], check=True)
            deadline = time.time() + 10.0
            while len(self.tracks) < MIN_FRAMES and time.time() < deadline:
                time.sleep(0.2)

        transform = self.tf_buffer.lookup_transform(FLOOR_FRAME, CAMERA_FRAME, rospy.Time(0),
                                                    rospy.Duration(5.0)).transform
        rotation, translation = matrix_of(transform)
        print(f'camera {translation[2]:.3f} m above the floor (true {true_height:.3f} m)')
        self.assertAlmostEqual(translation[2], true_height, delta=0.15)

        self.assertGreaterEqual(len(self.detections), MIN_FRAMES, 'frames on /detector/output')
        for array in self.detections:
            self.assertEqual(array.header.frame_id, FLOOR_FRAME)
            for d in array.detections:
                self.assertAlmostEqual(d.bottom.z, 0.0, delta=0.05)
                self.assertTrue(1.5 < d.height < 2.0, d.height)

        self.assertGreaterEqual(len(self.tracks), MIN_FRAMES, 'frames on /tracker/results')
        last = self.tracks[-1]
        self.assertEqual(last.header.frame_id, FLOOR_FRAME)
        confirmed = [t for t in last.tracks if t.state in TRACK_CONFIRMED]
        self.assertEqual(len(confirmed), 5, [(t.id, t.state) for t in last.tracks])
        expected = [rotation @ true_floor_point(c, plane) + translation for c in REFERENCE_CENTRES]
        for point in expected:
            self.assertAlmostEqual(point[2], 0.0, delta=0.15)  # the floor frame's floor is the true one
        for track in confirmed:
            self.assertTrue(1.5 < track.height < 2.0, track.height)
            error = min(math.hypot(track.position.x - p[0], track.position.y - p[1]) for p in expected)
            print(f'track {track.id} at ({track.position.x:.2f}, {track.position.y:.2f}): {error:.3f} m off')
            self.assertLess(error, 0.15, f'track {track.id} is {error:.2f} m from every true floor position')
        # x is the camera's view direction along the floor: everybody is in front
        self.assertTrue(all(t.position.x > 1.0 for t in confirmed), [t.position.x for t in confirmed])


if __name__ == '__main__':
    rospy.init_node('five_people_fixed_camera_test')
    rostest.rosrun(PKG, 'five_people_fixed_camera', FivePeopleFixedCamera, sys.argv)
