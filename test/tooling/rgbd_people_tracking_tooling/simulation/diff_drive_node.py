"""rospy node `diff_drive_sim`: a simulated differential-drive base for closed-loop tests.

Subscribes
  cmd_vel   geometry_msgs/Twist   linear.x and angular.z; the robot stops ~cmd_timeout after the last one
Publishes (at ~rate, stamped with ROS time: simulated time when /use_sim_time is set)
  odom      nav_msgs/Odometry     pose of ~base_frame in ~odom_frame, twist in ~base_frame
  /tf       ~odom_frame -> ~base_frame (when ~publish_tf)
Private parameters (defaults in DiffDriveParams, diff_drive.py): rate 50, odom_frame odom,
base_frame base_link, publish_tf true, initial_x 0, initial_y 0, initial_yaw 0 (rad), cmd_timeout 0.5,
max_linear_speed / max_angular_speed / max_linear_accel / max_angular_accel 0 (= no limit).
When ROS time goes back (a restarted simulation), the robot restarts at the initial pose.
"""
import threading
import time

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry

from .diff_drive import DiffDriveParams, DiffDriveSimulator
from rgbd_people_tracking.follower.geometry import quaternion_from_yaw
from rgbd_people_tracking.follower.params import params_from_mapping
from rgbd_people_tracking.node_help import exit_if_help

# Small, fixed odometry covariance: the simulated pose is exact, but consumers divide by it.
_POSE_VARIANCE = 1e-4
_TWIST_VARIANCE = 1e-4


class DiffDriveSimNode:
    def __init__(self):
        self.params, unknown = params_from_mapping(
            DiffDriveParams, rospy.get_param("~", {}), source="private parameters")
        for key in unknown:
            rospy.logwarn("%s: unknown parameter ~%s ignored", rospy.get_name(), key)
        self._lock = threading.Lock()
        self._sim = None  # created at the first non-zero time (simulated time may not have started)
        self._last_warning = -float("inf")
        self._last_stamp = None
        self._odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
        self._tf_broadcaster = tf2_ros.TransformBroadcaster() if self.params.publish_tf else None
        self._cmd_sub = rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=1)

    def _on_cmd_vel(self, message):
        now = rospy.get_time()
        with self._lock:
            if self._sim is None:
                return
            try:
                self._sim.advance(now)  # the old command applies up to now
                self._sim.set_command(message.linear.x, message.angular.z, now)
            except ValueError as error:
                if time.monotonic() - self._last_warning > 2.0:
                    self._last_warning = time.monotonic()
                    rospy.logwarn("%s: cmd_vel ignored: %s", rospy.get_name(), error)

    def publish_step(self):
        stamp = rospy.Time.now()
        if stamp.is_zero() or stamp == self._last_stamp:
            return  # no time yet, or the clock has not moved since the last message (tf rejects repeats)
        self._last_stamp = stamp
        now = stamp.to_sec()
        with self._lock:
            if self._sim is None:
                self._sim = DiffDriveSimulator(self.params, start_time=now)
            elif now < self._sim.time:
                rospy.logwarn("%s: time went back by %.2f s: robot restarts at the initial pose",
                              rospy.get_name(), self._sim.time - now)
                self._sim.reset(self.params.initial_pose, now)
            pose = self._sim.advance(now)
            linear, angular = self._sim.linear, self._sim.angular

        qx, qy, qz, qw = quaternion_from_yaw(pose.yaw)
        odom = Odometry()
        odom.header.stamp = stamp
        odom.header.frame_id = self.params.odom_frame
        odom.child_frame_id = self.params.base_frame
        odom.pose.pose.position.x, odom.pose.pose.position.y = pose.x, pose.y
        o = odom.pose.pose.orientation
        o.x, o.y, o.z, o.w = qx, qy, qz, qw
        odom.twist.twist.linear.x = linear
        odom.twist.twist.angular.z = angular
        for i in range(6):
            odom.pose.covariance[7 * i] = _POSE_VARIANCE
            odom.twist.covariance[7 * i] = _TWIST_VARIANCE
        self._odom_pub.publish(odom)

        if self._tf_broadcaster is not None:
            transform = TransformStamped()
            transform.header.stamp = stamp
            transform.header.frame_id = self.params.odom_frame
            transform.child_frame_id = self.params.base_frame
            transform.transform.translation.x, transform.transform.translation.y = pose.x, pose.y
            r = transform.transform.rotation
            r.x, r.y, r.z, r.w = qx, qy, qz, qw
            self._tf_broadcaster.sendTransform(transform)

    def spin(self):
        rate = rospy.Rate(self.params.rate, reset=True)
        while not rospy.is_shutdown():
            self.publish_step()
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


def main(argv=None):
    exit_if_help(__doc__, argv)
    rospy.init_node("diff_drive_sim", argv=argv)
    try:
        node = DiffDriveSimNode()
    except ValueError as error:
        rospy.logfatal("%s: %s", rospy.get_name(), error)
        raise SystemExit(1)
    node.spin()
