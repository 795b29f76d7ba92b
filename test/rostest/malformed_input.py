#!/usr/bin/env python3
"""rostest (fuzz): malformed messages of every kind the graph takes in (PointCloud2 into the voxel
filter and into the detector, Image, CameraInfo, ground planes, DetectionArray, TrackArray) are
sent, one kind at a time, between good frames of five_people.pcd. The nodelet manager never dies
(same pid), no detection is stamped with a malformed frame's stamp, every bad kind is named in the
log, each good frame after a bad one still gives the five people, the tracks confirmed before
the bad input keep their ids, the follower never takes an absurd track as its target, and every stage counts its
refusals on /diagnostics.

Skips, naming the file, when ../shared/data/five_people.pcd is absent.
"""
import copy
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest
import xmlrpc.client

import numpy as np
import rosbag
import rosgraph
import rosnode
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image, PointCloud2, PointField
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from rgbd_people_tracking.msg import Detection, DetectionArray, GroundPlaneStamped, Track, TrackArray

from five_people_detection import GROUND, shared_data
from graph_ready import wait_for_graph

PKG = 'rgbd_people_tracking'
MANAGER = '/rgbd_people_tracking_manager'
FOLLOWER = '/person_follower'
CLOUD_TOPIC = '/camera/depth_registered/points'
VOXEL_TOPIC = '/camera/voxel_grid/output'
IMAGE_TOPIC = '/camera/rgb/image_color'
INFO_TOPIC = '/camera/rgb/camera_info'
GROUND_TOPIC = '/camera/ground_initialization/output'
OPTICAL = 'camera_rgb_optical_frame'
PEOPLE = 5
BAD_TRACK_ID = 999
# The tracker core's warnings share one 5 s throttle on main; its kinds are sent this far apart so
# each is logged (the follower's throttle is per kind, 2 s).
TRACKER_WARNING_GAP = 5.5
GOOD_PLANE = [float(c) for c in GROUND.split(',')]


def read_bag(path):
    """The first message of each topic of a bag, as the sensor_msgs / tf2_msgs classes."""
    classes = {'sensor_msgs/PointCloud2': PointCloud2, 'sensor_msgs/Image': Image,
               'sensor_msgs/CameraInfo': CameraInfo, 'tf2_msgs/TFMessage': TFMessage}
    first = {}
    with rosbag.Bag(path) as bag:
        for topic, raw, _ in bag.read_messages(raw=True):
            if topic not in first:
                message = classes[raw[0]]()
                message.deserialize(raw[1])
                first[topic] = message
    return first


def changed(message, **fields):
    """A shallow copy of `message` with `fields` replaced (the data buffers are shared)."""
    out = copy.copy(message)
    out.header = copy.copy(message.header)
    for name, value in fields.items():
        setattr(out, name, value)
    return out


def with_field(cloud, name, **changes):
    fields = [copy.copy(f) for f in cloud.fields]
    for f in fields:
        if f.name == name:
            for key, value in changes.items():
                setattr(f, key, value)
    return changed(cloud, fields=fields)


class MalformedInput(unittest.TestCase):
    def setUp(self):
        pcd = shared_data('five_people.pcd')
        if not os.path.exists(pcd):
            self.skipTest(f'needs {os.path.normpath(pcd)}')
        with tempfile.TemporaryDirectory() as tmp:
            bag = os.path.join(tmp, 'five_people.bag')
            subprocess.run(['rosrun', PKG, 'pcd_to_bag', pcd, bag, '--ground', GROUND, '--frames', '1'],
                           check=True, stdout=subprocess.DEVNULL)
            recorded = read_bag(bag)
        self.cloud, self.image = recorded[CLOUD_TOPIC], recorded[IMAGE_TOPIC]
        self.info = recorded[INFO_TOPIC]

        self.log, self.detections, self.tracks, self.diagnostics, self.follower_status = [], [], [], [], []
        rospy.Subscriber('/rosout', Log, self.log.append, queue_size=5000)
        rospy.Subscriber('/detector/output', DetectionArray, self.detections.append, queue_size=200)
        rospy.Subscriber('/tracker/results', TrackArray, self.tracks.append, queue_size=200)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.diagnostics.append, queue_size=100)
        rospy.Subscriber(FOLLOWER + '/status', String, lambda m: self.follower_status.append(json.loads(m.data)),
                         queue_size=500)
        self.pub = {
            CLOUD_TOPIC: rospy.Publisher(CLOUD_TOPIC, PointCloud2, queue_size=5),
            VOXEL_TOPIC: rospy.Publisher(VOXEL_TOPIC, PointCloud2, queue_size=5),
            IMAGE_TOPIC: rospy.Publisher(IMAGE_TOPIC, Image, queue_size=5),
            INFO_TOPIC: rospy.Publisher(INFO_TOPIC, CameraInfo, queue_size=5, latch=True),
            GROUND_TOPIC: rospy.Publisher(GROUND_TOPIC, GroundPlaneStamped, queue_size=5),
            '/detector/output': rospy.Publisher('/detector/output', DetectionArray, queue_size=5),
            '/tracker/results': rospy.Publisher('/tracker/results', TrackArray, queue_size=5),
        }
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        transforms = [t for m in (recorded['/tf_static'], recorded['/tf']) for t in m.transforms]
        for t in transforms:
            t.header.stamp = rospy.Time.now()
        self.static_tf.sendTransform(transforms)
        wait_for_graph(subscribed_by=[(topic, MANAGER) for topic in (CLOUD_TOPIC, VOXEL_TOPIC, IMAGE_TOPIC, INFO_TOPIC,
                                                                     GROUND_TOPIC, '/detector/output')] +
                       [('/tracker/results', FOLLOWER)])
        self.pub[INFO_TOPIC].publish(self.stamped(self.info, rospy.Time.now()))
        time.sleep(1.0)
        self.bad_stamps = []

    # --- sending ---------------------------------------------------------------------------
    @staticmethod
    def stamped(message, stamp):
        out = changed(message)
        out.header.stamp = stamp
        out.header.frame_id = OPTICAL
        return out

    @staticmethod
    def frame_stamp():
        """Now, to the microsecond: pcl::PointCloud headers (and so the detections) keep no more."""
        now = rospy.Time.now()
        return rospy.Time(now.secs, now.nsecs // 1000 * 1000)

    def good_frame(self, timeout=6.0):
        """Publishes the good image and cloud; the DetectionArray stamped with them (or None)."""
        stamp = self.frame_stamp()
        self.pub[IMAGE_TOPIC].publish(self.stamped(self.image, stamp))
        time.sleep(0.02)
        self.pub[CLOUD_TOPIC].publish(self.stamped(self.cloud, stamp))
        deadline = time.time() + timeout
        while time.time() < deadline:
            found = [a for a in list(self.detections) if a.header.stamp == stamp]
            if found:
                time.sleep(0.05)  # the tracker's result for this frame
                return found[0]
            time.sleep(0.02)
        return None

    def bad_frame(self, topic, message, with_cloud=False, with_image=False):
        """Publishes a malformed message stamped like a frame, with the good image (and cloud) of that
        stamp when `with_image` (`with_cloud`), so a detection would come out if it got through."""
        stamp = self.frame_stamp()
        self.bad_stamps.append(stamp)
        if with_image:
            self.pub[IMAGE_TOPIC].publish(self.stamped(self.image, stamp))
            time.sleep(0.02)
        self.pub[topic].publish(self.stamped(message, stamp))
        if with_cloud:
            time.sleep(0.02)
            self.pub[CLOUD_TOPIC].publish(self.stamped(self.cloud, stamp))
        time.sleep(0.3)

    def bad_cloud(self, topic, cloud):
        self.bad_frame(topic, cloud, with_image=True)

    def bad_image(self, image):
        self.bad_frame(IMAGE_TOPIC, image, with_cloud=True)

    def bad_info(self, info):
        self.bad_frame(INFO_TOPIC, info)

    def bad_ground(self, coefficients):
        plane = GroundPlaneStamped(coefficients=coefficients, source='malformed_input test')
        self.bad_frame(GROUND_TOPIC, plane)

    def bad_detections(self, bottom=(2.0, 0.0), frame_id='odom', confidence=2.0, bins=None):
        array = DetectionArray()
        array.header.stamp = rospy.Time.now()
        array.header.frame_id = frame_id
        array.sensor_frame = OPTICAL
        d = Detection(sensor_frame=OPTICAL, stamp=array.header.stamp, height=1.7, confidence=confidence)
        d.bottom.x, d.bottom.y = bottom
        if bins:
            d.histogram_bins_per_channel = 2
            d.color_histogram = [1.0 / bins] * bins
        array.detections.append(d)
        self.pub['/detector/output'].publish(array)
        time.sleep(0.2)

    def bad_tracks(self, x=2.0, vx=0.0, covariance=0.01):
        array = TrackArray()
        array.header.stamp = rospy.Time.now()
        array.header.frame_id = 'odom'
        t = Track(id=BAD_TRACK_ID, state=Track.VISIBLE, height=1.7, confidence=2.0)
        t.position.x, t.position.y, t.velocity.x = x, 0.0, vx
        t.covariance = [covariance] * 16
        array.tracks.append(t)
        self.pub['/tracker/results'].publish(array)
        time.sleep(0.2)

    # --- the kinds ----------------------------------------------------------------------------
    def kinds(self):
        """(name, send, words the log must contain, group of spaced kinds or None)."""
        c, i, n = self.cloud, self.image, self.info
        half = np.frombuffer(i.data, np.uint8).reshape(i.height, i.width, 3)[::2, ::2].copy()
        tilted = [0.0, 0.7071, 0.7071, -1.26614]
        return [
            ('detection with a NaN position', lambda: self.bad_detections(bottom=(math.nan, 0.0)),
             ['non-finite position'], 'tracker'),
            ('cloud data shorter than row_step * height (1 byte)', lambda: self.bad_cloud(
                CLOUD_TOPIC, changed(c, data=b'\x00')), ['[cloud data size]', CLOUD_TOPIC], None),
            ('cloud row_step 0', lambda: self.bad_cloud(CLOUD_TOPIC, changed(c, row_step=0, data=b'')),
             ['[cloud row_step too small]', CLOUD_TOPIC], None),
            ('cloud width * height overflowing 32 bits', lambda: self.bad_cloud(
                CLOUD_TOPIC, changed(c, width=65536, height=65537, row_step=32 * 65536)),
             ['[cloud size overflow]', CLOUD_TOPIC], None),
            ('cloud point_step 0', lambda: self.bad_cloud(CLOUD_TOPIC, changed(c, point_step=0)),
             ['[cloud point_step 0]', CLOUD_TOPIC], None),
            ('cloud field y offset past point_step', lambda: self.bad_cloud(
                CLOUD_TOPIC, with_field(c, 'y', offset=40)), ['[cloud field outside point]', "'y'"], None),
            ('cloud x as FLOAT64', lambda: self.bad_cloud(CLOUD_TOPIC, with_field(c, 'x', datatype=PointField.FLOAT64)),
             ['[cloud xyz datatype]', "'x' is 1 x FLOAT64"], None),
            ('cloud rgb as UINT16',
             lambda: self.bad_cloud(CLOUD_TOPIC, with_field(c, 'rgb', datatype=PointField.UINT16)),
             ['[cloud rgb datatype]', CLOUD_TOPIC], None),
            ('cloud field of unknown datatype 42',
             lambda: self.bad_cloud(CLOUD_TOPIC, with_field(c, 'rgb', datatype=42)),
             ['[cloud field datatype]', 'unknown datatype 42'], None),
            ('cloud big-endian', lambda: self.bad_cloud(CLOUD_TOPIC, changed(c, is_bigendian=True)),
             ['[cloud byte order]', CLOUD_TOPIC], None),
            # The header of a 4000x3000 cloud (the check comes before any byte is read, so its data
            # need not be sent: the 819 MB case of issue 10 is refused from the header alone).
            ('cloud of 4000 x 3000 points', lambda: self.bad_cloud(
                CLOUD_TOPIC, changed(c, width=4000, height=3000, row_step=32 * 4000)),
             ['[cloud too large]', 'max_points'], None),
            ('detection 1e9 m away', lambda: self.bad_detections(bottom=(1e9, 0.0)),
             ['farther than max_abs_coordinate'], 'tracker'),
            ('cloud without a z field', lambda: self.bad_cloud(
                CLOUD_TOPIC, changed(c, fields=[f for f in c.fields if f.name != 'z'])),
             ['[cloud without xyz]', CLOUD_TOPIC], None),
            ('voxel cloud whose row_step is larger than its data', lambda: self.bad_cloud(
                VOXEL_TOPIC, changed(c, row_step=2 * c.row_step)), ['[cloud data size]', VOXEL_TOPIC], None),
            ('voxel cloud row_step < width * point_step', lambda: self.bad_cloud(
                VOXEL_TOPIC, changed(c, row_step=16 * c.width)), ['[cloud row_step too small]', VOXEL_TOPIC], None),
            ('voxel cloud field count overflowing point_step', lambda: self.bad_cloud(
                VOXEL_TOPIC, with_field(c, 'rgb', count=0xFFFFFFFF)), ['[cloud field outside point]', VOXEL_TOPIC],
             None),
            ('voxel cloud z as UINT8',
             lambda: self.bad_cloud(VOXEL_TOPIC, with_field(c, 'z', datatype=PointField.UINT8)),
             ['[cloud xyz datatype]', VOXEL_TOPIC], None),
            ('voxel cloud width * height overflowing 32 bits', lambda: self.bad_cloud(
                VOXEL_TOPIC, changed(c, width=0x10000, height=0x10001, row_step=0, data=b'')),
             ['[cloud size overflow]', VOXEL_TOPIC], None),
            ('detections in an unknown frame', lambda: self.bad_detections(frame_id='nowhere'), ['nowhere'], None),
            ('image data shorter than step * height', lambda: self.bad_image(changed(i, data=i.data[:100])),
             ['[image data size]', IMAGE_TOPIC], None),
            ('image step < width * 3', lambda: self.bad_image(changed(i, step=i.width)),
             ['[image step too small]', IMAGE_TOPIC], None),
            ('image of unknown encoding', lambda: self.bad_image(changed(i, encoding='yuv9000')),
             ['[image encoding]', 'yuv9000'], None),
            ('image of 0 x 0 pixels', lambda: self.bad_image(changed(i, width=0, height=0, step=0, data=b'')),
             ['[image empty]', IMAGE_TOPIC], None),
            ('image width * height overflowing', lambda: self.bad_image(
                changed(i, width=0x80000000, height=0x80000000, step=0, data=b'')),
             ['[image too large]', IMAGE_TOPIC], None),
            ('image size disagreeing with camera_info', lambda: self.bad_image(
                changed(i, width=half.shape[1], height=half.shape[0], step=3 * half.shape[1], data=half.tobytes())),
             ['disagrees with camera_info'], None),
            ('detection colour histogram of 8 bins', lambda: self.bad_detections(bins=8), ['8 bins, expected'],
             'tracker'),
            ('camera_info fx 0', lambda: self.bad_info(changed(n, K=[0.0] + list(n.K[1:]))),
             ['[camera_info focal length]', INFO_TOPIC], None),
            ('camera_info K with NaN', lambda: self.bad_info(changed(n, K=list(n.K[:2]) + [math.nan] + list(n.K[3:]))),
             ['[camera_info K]', INFO_TOPIC], None),
            ('camera_info principal point outside the image', lambda: self.bad_info(
                changed(n, K=list(n.K[:2]) + [5000.0] + list(n.K[3:]))), ['[camera_info principal point]'], None),
            ('camera_info of 0 x 0 pixels', lambda: self.bad_info(changed(n, width=0, height=0)),
             ['[camera_info size]', INFO_TOPIC], None),
            ('ground plane 5 m from the sensor', lambda: self.bad_ground(GOOD_PLANE[:3] + [-5.0]),
             ['[ground plane too far]', GROUND_TOPIC, 'keeping the last good plane'], None),
            ('ground plane through the sensor', lambda: self.bad_ground(GOOD_PLANE[:3] + [0.0]),
             ['[ground plane through sensor]', GROUND_TOPIC], None),
            ('ground plane with a zero normal', lambda: self.bad_ground([0.0, 0.0, 0.0, -1.2]),
             ['[ground plane normal]', GROUND_TOPIC], None),
            ('ground plane with NaN', lambda: self.bad_ground([math.nan, 1.0, 0.0, -1.2]),
             ['[ground plane not finite]', GROUND_TOPIC], None),
            ('ground plane 45 degrees from the floor in tf', lambda: self.bad_ground(tilted),
             ['[ground plane disagrees with tf]', GROUND_TOPIC], None),
            ('track at x = 1.79e308', lambda: self.bad_tracks(x=1.79e308), ['field x = 1.79e+308 is absurd'], None),
            ('track velocity 1.7e308', lambda: self.bad_tracks(vx=1.7e308), ['field vx = 1.7e+308 is absurd'], None),
            ('track with a NaN covariance', lambda: self.bad_tracks(covariance=math.nan), ['covariance[0] = nan'],
             None),
            ('detection with a NaN confidence', lambda: self.bad_detections(confidence=math.nan),
             ['non-finite confidence'], 'tracker'),
        ]

    # --- checks ---------------------------------------------------------------------------------
    def manager_pid(self):
        uri = rosnode.get_api_uri(rosgraph.Master('/malformed_input_test'), MANAGER)
        return xmlrpc.client.ServerProxy(uri).getPid('/malformed_input_test')[2]

    def logged(self, words):
        return any(all(w in m.msg for w in words) for m in list(self.log))

    def confirmed_ids(self, stamp):
        arrays = [a for a in list(self.tracks) if a.header.stamp == stamp and a.header.frame_id == 'odom'
                  and all(t.id != BAD_TRACK_ID for t in a.tracks)]
        return sorted(t.id for t in arrays[-1].tracks if t.state == Track.VISIBLE) if arrays else None

    def test_malformed_messages_are_refused_and_named_and_good_frames_still_give_people(self):
        started = time.time()
        for _ in range(12):  # warm-up: the tracker confirms the five people
            last = self.good_frame()
        self.assertIsNotNone(last, 'no detection of the good frames before any bad input')
        self.assertEqual(len(last.detections), PEOPLE, 'five_people.pcd gave another number of people')
        ids_before = self.confirmed_ids(last.header.stamp)
        self.assertTrue(ids_before, 'no confirmed track after the warm-up')
        pid = self.manager_pid()

        kinds = self.kinds()
        self.assertGreaterEqual(len(kinds), 30)
        last_in_group, missed = {}, []
        for name, send, _, group in kinds:
            while group and time.time() - last_in_group.get(group, -1e9) < TRACKER_WARNING_GAP:
                self.good_frame()
            send()
            if group:
                last_in_group[group] = time.time()
            after = self.good_frame()
            if after is None or len(after.detections) != PEOPLE:
                missed.append(f'{name}: {"no detection" if after is None else len(after.detections)} after it')
        last = self.good_frame()
        time.sleep(1.5)
        rospy.loginfo('malformed_input: %d kinds in %.1f s', len(kinds), time.time() - started)

        self.assertTrue(rosnode.rosnode_ping(MANAGER, max_count=1), 'the nodelet manager died')
        self.assertEqual(self.manager_pid(), pid, 'the nodelet manager was restarted (it crashed)')
        self.assertTrue(rosnode.rosnode_ping(FOLLOWER, max_count=1), 'the follower died')
        self.assertEqual(missed, [], 'good frames after bad ones did not give the five people')
        bad = set(self.bad_stamps)
        from_bad = [a.header.stamp.to_sec() for a in list(self.detections) if a.header.stamp in bad]
        self.assertEqual(from_bad, [], 'detections came out of malformed frames')
        unnamed = [name for name, _, words, _ in kinds if not self.logged(words)]
        self.assertEqual(unnamed, [], 'bad kinds not named in the log')
        ids_after = self.confirmed_ids(last.header.stamp) or []
        self.assertTrue(set(ids_before) <= set(ids_after), f'confirmed tracks {ids_before} became {ids_after}')
        self.assertFalse([s for s in self.follower_status if s.get('target_id') == BAD_TRACK_ID],
                         'the follower took an absurd track as its target')
        self.assertTrue(all(math.isfinite(s['angular']) and math.isfinite(s['linear']) for s in self.follower_status))

        refusals = {}
        for array in list(self.diagnostics):
            for status in array.status:
                if status.name.startswith('rgbd_people_tracking: input of '):
                    refusals[status.hardware_id] = {v.key: int(v.value) for v in status.values}
        for stage, topic in (('/camera/voxel_grid', CLOUD_TOPIC), ('/camera/people_detector', VOXEL_TOPIC),
                             ('/camera/people_detector', IMAGE_TOPIC), ('/camera/people_detector', INFO_TOPIC),
                             ('/camera/people_detector', GROUND_TOPIC), ('/tracker', IMAGE_TOPIC)):
            self.assertGreater(refusals.get(stage, {}).get('refused on ' + topic, 0), 0,
                               f'{stage} shows no refusal on {topic} on /diagnostics: {refusals}')


if __name__ == '__main__':
    rospy.init_node('malformed_input_test')
    rostest.rosrun(PKG, 'malformed_input', MalformedInput, sys.argv)
