#!/usr/bin/env python3
"""rostest: dynamic_reconfigure on the running stages (live_parameters.test). A value set at start-up
(the tracker's delete_after: 120 in yaml, beyond the 60 s the old cfg range allowed) is what the
reconfigure server starts from, and it stays 120 when another field is changed. Retuning the voxel
filter's voxel_size moves the detector's voxel size with it (one voxel size for the module)."""
import time
import unittest

import rospy
import rostest
from dynamic_reconfigure.client import Client

PKG = 'rgbd_people_tracking'


def wait_for_param(name, expected, timeout=15.0):
    deadline = time.time() + timeout
    value = None
    while time.time() < deadline:
        value = rospy.get_param(name, None)
        if value is not None and abs(value - expected) < 1e-6:
            return value
        time.sleep(0.1)
    return value


def published_config(client, key, expected, timeout=10.0):
    """The server's config as last published on parameter_updates, once it shows key = expected
    (the client caches what it received; an update's answer may come before the topic catches up)."""
    deadline = time.time() + timeout
    config = client.get_configuration(timeout=timeout)
    while abs(config[key] - expected) > 1e-9 and time.time() < deadline:
        time.sleep(0.1)
        config = client.get_configuration(timeout=timeout)
    return config


class LiveParameters(unittest.TestCase):
    def test_start_up_value_survives_reconfiguring_another_field(self):
        tracker = Client('/tracker', timeout=30)
        self.assertAlmostEqual(tracker.get_configuration(timeout=10)['delete_after'], 120.0)
        answer = tracker.update_configuration({'gate_distance': 6.0})
        self.assertAlmostEqual(answer['gate_distance'], 6.0)
        self.assertAlmostEqual(answer['delete_after'], 120.0,
                               msg='reconfiguring gate_distance changed delete_after (clamped to the cfg range?)')
        config = published_config(tracker, 'gate_distance', 6.0)
        self.assertAlmostEqual(config['gate_distance'], 6.0)
        self.assertAlmostEqual(config['delete_after'], 120.0)
        self.assertAlmostEqual(rospy.get_param('/tracker/delete_after'), 120.0)

    def test_an_inconsistent_request_keeps_the_previous_values(self):
        detector = Client('/camera/people_detector', timeout=30)
        before = detector.get_configuration(timeout=10)
        after = detector.update_configuration({'min_height': 2.5, 'max_height': 2.0})
        self.assertAlmostEqual(after['min_height'], before['min_height'])
        self.assertAlmostEqual(after['max_height'], before['max_height'])

    def test_retuning_the_voxel_size_moves_the_detector_too(self):
        in_use = '/camera/people_detector/voxel_size_in_use'
        self.assertAlmostEqual(wait_for_param(in_use, 0.06), 0.06, places=5)
        voxel_filter = Client('/camera/voxel_grid', timeout=30)
        self.assertAlmostEqual(voxel_filter.update_configuration({'voxel_size': 0.08})['voxel_size'], 0.08)
        self.assertAlmostEqual(wait_for_param(in_use, 0.08), 0.08, places=5,
                               msg='the detector did not follow the voxel filter\'s voxel_size')
        voxel_filter.update_configuration({'voxel_size': 0.06})
        self.assertAlmostEqual(wait_for_param(in_use, 0.06), 0.06, places=5)


if __name__ == '__main__':
    rospy.init_node('live_parameters_test')
    rostest.rosrun(PKG, 'live_parameters', LiveParameters)
