#!/usr/bin/env python3
"""rostest: two people detectors in one nodelet manager, each sent clouds but no camera_info, each
log their own "waiting for camera_info" warning within one throttle period. With ROS_WARN_THROTTLE
(one timer per line of code, shared by the manager's nodelets) the second detector stayed silent.
"""
import struct
import sys
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2, PointField

from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
CAMERAS = ('cam1', 'cam2')


def small_cloud(frame_id):
    """A 4 x 4 organized XYZRGB cloud 2 m in front of the sensor."""
    fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
              for i, n in enumerate(('x', 'y', 'z', 'rgb'))]
    colour = struct.unpack('<f', struct.pack('<I', 0x808080))[0]
    data = b''.join(struct.pack('<4f', 0.1 * (i % 4), 0.1 * (i // 4), 2.0, colour) for i in range(16))
    cloud = PointCloud2(height=4, width=4, fields=fields, is_bigendian=False, point_step=16, row_step=64,
                        data=data, is_dense=True)
    cloud.header.frame_id = frame_id
    return cloud


class DetectorLogThrottle(unittest.TestCase):
    def test_each_detector_logs_its_own_warning(self):
        log = []
        rospy.Subscriber('/rosout', Log, log.append, queue_size=500)
        publishers = {cam: rospy.Publisher(f'/{cam}/voxel_grid/output', PointCloud2, queue_size=5)
                      for cam in CAMERAS}
        wait_for_graph(subscribed=[f'/{cam}/voxel_grid/output' for cam in CAMERAS],
                       subscribed_by=[('/rosout', rospy.get_name())])
        time.sleep(1.0)
        deadline = time.time() + 4.0  # within one throttle period (5 s)

        def warned(cam):
            return any(m.level == Log.WARN and 'waiting for camera_info' in m.msg and f'/{cam}/rgb/camera_info' in m.msg
                       for m in list(log))
        while time.time() < deadline and not all(warned(cam) for cam in CAMERAS):
            for cam in CAMERAS:
                cloud = small_cloud(f'{cam}_rgb_optical_frame')
                cloud.header.stamp = rospy.Time.now()
                publishers[cam].publish(cloud)
            time.sleep(0.2)
        for cam in CAMERAS:
            self.assertTrue(warned(cam), f'the detector of {cam} logged no warning of its own; /rosout had: '
                                         f'{[m.msg for m in log if m.level >= Log.WARN]}')


if __name__ == '__main__':
    rospy.init_node('detector_log_throttle_test')
    rostest.rosrun(PKG, 'detector_log_throttle', DetectorLogThrottle, sys.argv)
