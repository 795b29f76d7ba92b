#!/usr/bin/env python3
"""rostest: bad input reaches the detection module and the tracker (empty, unorganized, all-NaN and
colourless clouds, an image that disagrees with camera_info, absurd and misframed detections); each
gets a clear message on /rosout, the nodelets stay up, and good frames afterwards still give people
and tracks.
"""
import math
import sys
import time
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2, PointField

from rgbd_people_tracking_tooling.harness import frame_messages
from rgbd_people_tracking.msg import Detection, DetectionArray, TrackArray

from graph_ready import rendered_sensor_with_tf, wait_for_graph

PKG = 'rgbd_people_tracking'
MANAGER = '/rgbd_people_tracking_manager'


def xyz_cloud(header, points, height, width):
    """An XYZ-only PointCloud2 (no rgb field)."""
    fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1) for i, n in enumerate('xyz')]
    data = np.asarray(points, dtype='<f4').reshape(-1, 3)
    return PointCloud2(header=header, height=height, width=width, fields=fields, is_bigendian=False,
                       point_step=12, row_step=12 * width, data=data.tobytes(), is_dense=False)


class BadInput(unittest.TestCase):
    def setUp(self):
        self.log, self.detections, self.tracks = [], [], []
        rospy.Subscriber('/rosout', Log, self.log.append, queue_size=500)  # what every node logs
        rospy.Subscriber('/detector/output', DetectionArray, self.detections.append, queue_size=100)
        rospy.Subscriber('/tracker/results', TrackArray, self.tracks.append, queue_size=100)
        self.cloud_pub = rospy.Publisher('/camera/depth_registered/points', PointCloud2, queue_size=5)
        self.image_pub = rospy.Publisher('/camera/rgb/image_color', frame_messages.Image, queue_size=5)
        self.info_pub = rospy.Publisher('/camera/rgb/camera_info', frame_messages.CameraInfo, queue_size=5, latch=True)
        self.detections_pub = rospy.Publisher('/detector/output', DetectionArray, queue_size=5)
        self.renderer, self.sensor, self.static_tf = rendered_sensor_with_tf('ci_short')
        wait_for_graph(subscribed=['/camera/depth_registered/points', '/camera/voxel_grid/output',
                                   '/camera/rgb/image_color', '/detector/output'])
        time.sleep(1.0)

    def publish_frame(self, t, cloud=None, image=None):
        frame = self.renderer.render(t)
        header = frame_messages.header(rospy.Time.now(), self.sensor.optical_frame)
        self.info_pub.publish(frame_messages.camera_info(header, frame.rgb_camera))
        self.image_pub.publish(image(header, frame) if image else frame_messages.image(header, frame.rgb, 'bgr8'))
        self.cloud_pub.publish(cloud(header, frame) if cloud else frame_messages.organized_cloud(header, frame))
        time.sleep(0.3)

    def logged(self, *words):
        return any(all(w in m.msg for w in words) for m in self.log)

    def test_bad_input_is_reported_and_the_graph_keeps_working(self):
        bad_clouds = {
            'empty': lambda h, f: xyz_cloud(h, np.zeros((0, 3)), 1, 0),
            'unorganized': lambda h, f: xyz_cloud(h, np.random.default_rng(1).uniform(1, 3, (500, 3)), 1, 500),
            'all NaN': lambda h, f: xyz_cloud(h, np.full((120 * 160, 3), np.nan), 120, 160),
            'no rgb': lambda h, f: xyz_cloud(h, np.random.default_rng(2).uniform(1, 3, (120 * 160, 3)), 120, 160),
        }
        for name, cloud in bad_clouds.items():
            self.publish_frame(0.5, cloud=cloud)
        # An image whose size disagrees with camera_info.
        self.publish_frame(0.5, image=lambda h, f: frame_messages.image(h, f.rgb[::2, ::2].copy(), 'bgr8'))
        # Absurd detections straight to the tracker: NaN, far away, wrong frame.
        for position, frame_id in (((math.nan, 0.0), 'odom'), ((1e9, 0.0), 'odom'), ((1.0, 0.0), 'nowhere')):
            array = DetectionArray()
            array.header.stamp = rospy.Time.now()
            array.header.frame_id = frame_id
            array.sensor_frame = self.sensor.optical_frame
            d = Detection(sensor_frame=self.sensor.optical_frame, stamp=array.header.stamp, height=1.7, confidence=2.0,
                          evidence=1.5)
            d.bottom.x, d.bottom.y = position
            array.detections.append(d)
            self.detections_pub.publish(array)
            time.sleep(0.2)
        time.sleep(1.0)

        for node in (MANAGER,):
            self.assertTrue(rosnode.rosnode_ping(node, max_count=1), f'{node} died')
        self.assertTrue(self.logged('empty cloud'), 'no message about the empty cloud')
        self.assertTrue(self.logged('not organized'), 'no message about the unorganized cloud')
        self.assertTrue(self.logged('no finite point') or self.logged('NaN'), 'no message about the NaN cloud')
        self.assertTrue(self.logged('no rgb field'), 'no message about the colourless cloud')
        self.assertTrue(self.logged('disagrees with camera_info'), 'no message about the image size')
        self.assertTrue(self.logged('nowhere'), 'no message about detections in an unknown frame')
        self.assertTrue(any('tracker' in m.msg and ('nan' in m.msg.lower() or 'absurd' in m.msg.lower()
                                                    or 'finite' in m.msg.lower()) for m in self.log),
                        'no message about the NaN / absurd detections')

        # Good frames still give people and tracks.
        before = len(self.tracks)
        for k in range(15):
            self.publish_frame(1.0 + k / 15.0)
        time.sleep(1.0)
        people = [a for a in self.detections if a.header.frame_id == 'odom' and a.detections]
        self.assertGreater(len(people), 5, 'no people detected after the bad input')
        self.assertTrue(any(t.state == t.VISIBLE for a in self.tracks[before:] for t in a.tracks),
                        'no confirmed track after the bad input')


if __name__ == '__main__':
    rospy.init_node('bad_input_test')
    rostest.rosrun(PKG, 'bad_input', BadInput, sys.argv)
