"""rospy node `person_follower`: drives the robot after one person of the tracker's results.

This is the only follower module that imports rospy; the logic is in person_follower.py.

Subscribes
  tracker/results   rgbd_people_tracking/TrackArray   tracks in a fixed frame (e.g. odom)
  ~target_id        std_msgs/Int32    >= 0: follow that id; -1: nearest person in front; < -1: nobody
  /tf, /tf_static                     robot pose: <tracks frame> -> ~base_frame
Publishes (every control step, at ~rate)
  cmd_vel           geometry_msgs/Twist      zero whenever the follower is stopped
  ~status           std_msgs/String          JSON: state, reason (a StopReason value), detail, target...,
                                             time (the control step's ROS time, s)
  ~target_position  geometry_msgs/PointStamped  the target in ~base_frame, while there is one
Parameters: see config/follower.yaml (all private, read once at start-up).
"""
import re
import threading
import time

import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped, Twist
from std_msgs.msg import Int32, String

from .geometry import pose_from_transform
from .params import FollowerParams
from .person_follower import PersonFollower
from .tracks import people_from_track_array
from ..node_help import exit_if_help


class _WallClockThrottle:
    """At most one message per key every `period` wall-clock seconds (ROS time may jump)."""

    def __init__(self, period):
        self._period = period
        self._last = {}

    def __call__(self, key):
        now = time.monotonic()
        if now - self._last.get(key, -float("inf")) >= self._period:
            self._last[key] = now
            return True
        return False


class FollowerNode:
    def __init__(self):
        from rgbd_people_tracking.msg import TrackArray

        raw_params = rospy.get_param("~", {})
        self.params, unknown = FollowerParams.from_mapping(
            raw_params, source="private parameters")
        for key in unknown:
            rospy.logwarn("%s: unknown parameter ~%s ignored (see config/follower.yaml)", rospy.get_name(), key)
        self._throttle = _WallClockThrottle(self.params.log_throttle_period)
        self._lock = threading.Lock()
        self._follower = PersonFollower(self.params)

        self._tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(10.0))
        self._tf_listener = tf2_ros.TransformListener(self._tf_buffer)
        self._cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self._status_pub = rospy.Publisher("~status", String, queue_size=1)
        self._target_pub = rospy.Publisher("~target_position", PointStamped, queue_size=1)
        self._tracks_sub = rospy.Subscriber("tracker/results", TrackArray, self._on_tracks, queue_size=1)
        self._target_sub = rospy.Subscriber("~target_id", Int32, self._on_target_id, queue_size=10)
        rospy.loginfo("%s: following %s, %.2f m behind, at %.0f Hz", rospy.get_name(),
                      _describe_request(self.params.initial_target_id), self.params.follow_distance,
                      self.params.rate)

    def _on_tracks(self, message):
        receive_time = rospy.get_time()
        people, problems = people_from_track_array(message)
        for problem in problems:
            # One throttle per kind of problem (the text without its numbers), so a second kind is not hidden.
            if self._throttle("bad track " + re.sub(r"[-+.\d]+", "#", problem)):
                rospy.logwarn("%s: %s (track ignored)", rospy.get_name(), problem)
        with self._lock:
            ignored = self._follower.on_tracks(message.header.stamp.to_sec(), receive_time,
                                               message.header.frame_id, people)
        if ignored and self._throttle("ignored tracks"):
            rospy.logwarn("%s: ignoring a TrackArray: %s", rospy.get_name(), ignored)

    def _on_target_id(self, message):
        with self._lock:
            self._follower.request_target(message.data)
        rospy.loginfo("%s: now following %s", rospy.get_name(), _describe_request(message.data))

    def _robot_pose(self, frame):
        """(Pose2D of the base in `frame`, stamp in seconds or None for a static transform), or (None, None)."""
        try:
            transform = self._tf_buffer.lookup_transform(frame, self.params.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as error:
            if self._throttle("tf"):
                rospy.logwarn("%s: no transform %s -> %s: %s", rospy.get_name(), frame,
                              self.params.base_frame, error)
            return None, None
        t, q = transform.transform.translation, transform.transform.rotation
        pose, problem = pose_from_transform(t.x, t.y, q.x, q.y, q.z, q.w)
        if problem:
            if self._throttle("bad tf"):
                rospy.logwarn("%s: ignoring the transform %s -> %s: %s", rospy.get_name(), frame,
                              self.params.base_frame, problem)
            return None, None
        stamp = transform.header.stamp
        return pose, (None if stamp.is_zero() else stamp.to_sec())

    def control_step(self):
        now = rospy.Time.now()
        if now.is_zero():
            return  # simulated time has not started
        with self._lock:
            frame = self._follower.tracks_frame
            pose, pose_stamp = self._robot_pose(frame) if frame else (None, None)
            output = self._follower.step(now.to_sec(), pose, pose_stamp)

        twist = Twist()
        twist.linear.x = output.command.linear
        twist.angular.z = output.command.angular
        self._cmd_pub.publish(twist)
        self._status_pub.publish(String(data=output.status_text()))
        if output.target is not None:
            point = PointStamped()
            point.header.stamp = now
            point.header.frame_id = self.params.base_frame
            point.point.x, point.point.y = output.target.x, output.target.y
            self._target_pub.publish(point)

        if output.changed:
            self._throttle(output.reason.value)  # the repeats of this reason start from now
            log = rospy.loginfo if not output.stopped else rospy.logwarn
            log("%s: %s", rospy.get_name(), output.log_text())
        elif output.stopped and output.reason.value != "idle" and self._throttle(output.reason.value):
            rospy.logwarn("%s: still %s", rospy.get_name(), output.log_text())

    def spin(self):
        rate = rospy.Rate(self.params.rate, reset=True)  # reset: survive simulated time going back
        while not rospy.is_shutdown():
            self.control_step()
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break
        try:
            self._cmd_pub.publish(Twist())
        except rospy.ROSException:
            pass


def _describe_request(target_id):
    if target_id >= 0:
        return f"track {target_id}"
    if target_id == -1:
        return "the nearest person in front"
    return "nobody"


def main(argv=None):
    exit_if_help(__doc__, argv)
    rospy.init_node("person_follower", argv=argv)
    try:
        node = FollowerNode()
    except ImportError as error:
        rospy.logfatal("%s: %s: build the catkin workspace and source devel/setup.bash", rospy.get_name(), error)
        raise SystemExit(1)
    except ValueError as error:
        rospy.logfatal("%s: %s", rospy.get_name(), error)
        raise SystemExit(1)
    node.spin()
