#!/usr/bin/env python3
"""rostest: tracking.launch listening on /camera/depth_registered/points while the clouds come on
/camera/depth/points (a RealSense's name). Within 5 s of the voxel filter subscribing, /rosout has a
warning naming the topic it listens on and the one that exists, and /diagnostics a WARN for that
input; camera_info, which does arrive, stays OK."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, PointCloud2, PointField

from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
EXPECTED = '/camera/depth_registered/points'
WRONG = '/camera/depth/points'
INFO = '/camera/rgb/camera_info'
REPORT_WITHIN = 5.0  # s


class SilentInputs(unittest.TestCase):
    def setUp(self):
        self.log, self.diagnostics = [], []
        rospy.Subscriber('/rosout', Log, self.log.append, queue_size=500)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.diagnostics.append, queue_size=500)
        self.cloud_pub = rospy.Publisher(WRONG, PointCloud2, queue_size=2)
        self.info_pub = rospy.Publisher(INFO, CameraInfo, queue_size=2)
        self.stop = threading.Event()
        threading.Thread(target=self.publish, daemon=True).start()

    def tearDown(self):
        self.stop.set()

    def publish(self):
        cloud = PointCloud2(height=1, width=0, point_step=16, is_dense=True,
                            fields=[PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                                    for i, n in enumerate('xyz')])
        cloud.header.frame_id = 'camera_rgb_optical_frame'
        info = CameraInfo(width=640, height=480, K=[525.0, 0, 319.5, 0, 525.0, 239.5, 0, 0, 1])
        info.header.frame_id = 'camera_rgb_optical_frame'
        while not self.stop.is_set() and not rospy.is_shutdown():
            cloud.header.stamp = info.header.stamp = rospy.Time.now()
            self.cloud_pub.publish(cloud)
            self.info_pub.publish(info)
            time.sleep(0.1)

    def input_statuses(self, topic):
        return [s for a in self.diagnostics for s in a.status if s.name.endswith('input ' + topic)]

    def test_a_wrong_cloud_topic_is_reported(self):
        wait_for_graph(subscribed=[EXPECTED, INFO], subscribed_by=[('/rosout', rospy.get_name()),
                                                                   ('/diagnostics', rospy.get_name())])
        subscribed_at = time.time()
        deadline = subscribed_at + REPORT_WITHIN
        warnings = []
        while time.time() < deadline and not (warnings and self.input_statuses(EXPECTED)
                                              and self.input_statuses(EXPECTED)[-1].level == DiagnosticStatus.WARN):
            warnings = [m.msg for m in self.log if m.level == Log.WARN and EXPECTED in m.msg and 'no data' in m.msg]
            time.sleep(0.1)
        self.assertTrue(warnings, f'no warning naming {EXPECTED} within {REPORT_WITHIN} s; '
                                  f'/rosout had: {[m.msg for m in self.log if m.level >= Log.WARN]}')
        self.assertIn(WRONG, warnings[0], 'the warning does not name the cloud topic that exists')
        self.assertIn('sensor_msgs/PointCloud2', warnings[0])
        statuses = self.input_statuses(EXPECTED)
        self.assertTrue(statuses, f'no /diagnostics status for the input {EXPECTED}')
        self.assertEqual(statuses[-1].level, DiagnosticStatus.WARN, statuses[-1].message)
        self.assertIn('no data on ' + EXPECTED, statuses[-1].message)
        time.sleep(1.5)  # a status or two with camera_info flowing
        info = self.input_statuses(INFO)
        self.assertTrue(info, f'no /diagnostics status for the input {INFO}')
        self.assertEqual(info[-1].level, DiagnosticStatus.OK, info[-1].message)


if __name__ == '__main__':
    rospy.init_node('silent_inputs_test')
    rostest.rosrun(PKG, 'silent_inputs', SilentInputs, sys.argv)
