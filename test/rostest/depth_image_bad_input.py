#!/usr/bin/env python3
"""rostest: bad registered depth images into the detection path from images (depth_images:=true):
data shorter than height x step, a step shorter than a row, an 8-bit encoding, camera_info without
a focal length or for another size, an RGB image that is not a whole multiple of the depth size.
Each gets an error on /rosout naming the depth topic, the nodelet manager stays up, and good
rendered frames afterwards still give people in the fixed frame.
"""
import sys
import time
import unittest

import rosnode
import rospy
import rostest
from rosgraph_msgs.msg import Log

from rgbd_people_tracking_tooling.harness import frame_messages
from rgbd_people_tracking.msg import DetectionArray

from graph_ready import rendered_sensor_with_tf, wait_for_graph

PKG = 'rgbd_people_tracking'
MANAGER = '/rgbd_people_tracking_manager'
DEPTH_TOPIC = '/camera/depth_registered/image_raw'
DEPTH_INFO_TOPIC = '/camera/depth_registered/camera_info'


class DepthImageBadInput(unittest.TestCase):
    def setUp(self):
        self.log, self.detections = [], []
        rospy.Subscriber('/rosout', Log, self.log.append, queue_size=500)
        rospy.Subscriber('/detector/output', DetectionArray, self.detections.append, queue_size=100)
        self.depth_pub = rospy.Publisher(DEPTH_TOPIC, frame_messages.Image, queue_size=5)
        self.depth_info_pub = rospy.Publisher(DEPTH_INFO_TOPIC, frame_messages.CameraInfo,
                                              queue_size=5)
        self.image_pub = rospy.Publisher('/camera/rgb/image_color', frame_messages.Image, queue_size=5)
        self.info_pub = rospy.Publisher('/camera/rgb/camera_info', frame_messages.CameraInfo, queue_size=5,
                                        latch=True)
        self.renderer, self.sensor, self.static_tf = rendered_sensor_with_tf('ci_short')
        wait_for_graph(subscribed=[DEPTH_TOPIC, DEPTH_INFO_TOPIC, '/camera/voxel_grid/output',
                                   '/camera/rgb/image_color', '/detector/output'])
        time.sleep(1.0)

    def publish_frame(self, t, depth=None, depth_info=None, image=None):
        """One rendered frame; depth, depth_info and image may replace its messages."""
        frame = self.renderer.render(t)
        header = frame_messages.header(rospy.Time.now(), self.sensor.optical_frame)
        self.info_pub.publish(frame_messages.camera_info(header, frame.rgb_camera))
        self.image_pub.publish(image(header, frame) if image else frame_messages.image(header, frame.rgb, 'bgr8'))
        info = frame_messages.camera_info(header, frame.depth_camera)
        self.depth_info_pub.publish(depth_info(info) if depth_info else info)
        good_depth = frame_messages.depth_image(header, frame)
        self.depth_pub.publish(depth(good_depth) if depth else good_depth)
        time.sleep(0.3)

    def logged(self, *words):
        return any(all(w in m.msg for w in words) for m in self.log)

    def test_bad_depth_images_are_reported_and_the_graph_keeps_working(self):
        def truncated(m):
            m.data = m.data[:len(m.data) // 2]
            return m

        def short_step(m):
            m.step = m.width  # 1 byte per 4-byte pixel
            return m

        def eight_bit(m):
            m.encoding = '8UC1'
            return m

        def no_focal(info):
            info.K = [0.0] * 9
            info.P = [0.0] * 12
            return info

        def other_size(info):
            info.width, info.height = info.width // 2, info.height // 2
            return info

        self.publish_frame(0.5, depth=truncated)
        self.publish_frame(0.5, depth=short_step)
        self.publish_frame(0.5, depth=eight_bit)
        self.publish_frame(0.5, depth_info=no_focal)
        self.publish_frame(0.5, depth_info=other_size)
        self.publish_frame(0.5, image=lambda h, f: frame_messages.image(h, f.rgb[:-3, :-5].copy(), 'bgr8'))
        time.sleep(1.0)

        self.assertTrue(rosnode.rosnode_ping(MANAGER, max_count=1), f'{MANAGER} died')
        self.assertTrue(self.logged('[image data size]', DEPTH_TOPIC), 'no message about the truncated depth image')
        self.assertTrue(self.logged('[image step too small]', DEPTH_TOPIC), 'no message about the short step')
        self.assertTrue(self.logged("encoding is '8UC1'", DEPTH_TOPIC), 'no message about the encoding')
        self.assertTrue(self.logged('[camera_info focal length]', DEPTH_INFO_TOPIC),
                        'no message about the missing focal length')
        self.assertTrue(self.logged('camera_info is for', DEPTH_TOPIC), 'no message about the camera_info size')
        self.assertTrue(self.logged('whole multiple', DEPTH_TOPIC), 'no message about the RGB size')

        for k in range(15):
            self.publish_frame(1.0 + k / 15.0)
        time.sleep(1.0)
        people = [a for a in self.detections if a.header.frame_id == 'odom' and a.detections]
        self.assertGreater(len(people), 5, 'no people detected from good depth images after the bad ones')


if __name__ == '__main__':
    rospy.init_node('depth_image_bad_input_test')
    rostest.rosrun(PKG, 'depth_image_bad_input', DepthImageBadInput, sys.argv)
