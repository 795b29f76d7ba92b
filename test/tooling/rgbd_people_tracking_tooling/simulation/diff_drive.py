"""A differential-drive robot for closed-loop tests, without ROS.

The robot drives the last velocity command it got (optionally saturated and acceleration-limited
like a real base) until the command is older than cmd_timeout, then stops. Motion over each
sub-step is integrated exactly along a circular arc, so a constant command draws a circle of radius
v / w (or a straight line when w = 0) whatever the step size.
"""
import math
from dataclasses import dataclass

from rgbd_people_tracking.follower.control_law import ramp_toward
from rgbd_people_tracking.follower.geometry import Pose2D, wrap_angle


@dataclass(frozen=True)
class DiffDriveParams:
    """Parameters of the simulated base and of its node (diff_drive_sim's private parameters)."""
    rate: float = 50.0                # Hz: odometry and tf are published at this rate
    odom_frame: str = "odom"
    base_frame: str = "base_link"
    publish_tf: bool = True           # also broadcast odom_frame -> base_frame on /tf
    initial_x: float = 0.0            # m, in odom_frame (also where the robot restarts when time goes back)
    initial_y: float = 0.0            # m
    initial_yaw: float = 0.0          # rad
    cmd_timeout: float = 0.5          # s: a command older than this is replaced by a stop
    max_linear_speed: float = 0.0     # m/s, 0 = no limit
    max_angular_speed: float = 0.0    # rad/s, 0 = no limit
    max_linear_accel: float = 0.0     # m/s^2, 0 = the base follows commands instantly
    max_angular_accel: float = 0.0    # rad/s^2, 0 = instantly
    max_substep: float = 0.01         # s: longest step integrated at constant velocity

    @property
    def initial_pose(self):
        return Pose2D(self.initial_x, self.initial_y, self.initial_yaw)

    def __post_init__(self):
        for name in ("initial_x", "initial_y", "initial_yaw"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"diff-drive parameter '{name}' must be finite, got {getattr(self, name)!r}")
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise ValueError(f"diff-drive parameter 'rate' must be > 0, got {self.rate!r}")
        if not self.odom_frame or not self.base_frame or self.odom_frame == self.base_frame:
            raise ValueError(f"diff-drive parameters 'odom_frame' ({self.odom_frame!r}) and 'base_frame' "
                             f"({self.base_frame!r}) must be two different non-empty names")
        if not (math.isfinite(self.cmd_timeout) and self.cmd_timeout > 0):
            raise ValueError(f"diff-drive parameter 'cmd_timeout' must be > 0, got {self.cmd_timeout!r}")
        if not (math.isfinite(self.max_substep) and self.max_substep > 0):
            raise ValueError(f"diff-drive parameter 'max_substep' must be > 0, got {self.max_substep!r}")
        for name in ("max_linear_speed", "max_angular_speed", "max_linear_accel", "max_angular_accel"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"diff-drive parameter '{name}' must be >= 0 (0 = no limit), got {value!r}")


def integrate_arc(pose, linear, angular, dt):
    """Pose after driving at constant (linear, angular) velocity for dt seconds."""
    if abs(angular) < 1e-9:
        return Pose2D(pose.x + linear * dt * math.cos(pose.yaw), pose.y + linear * dt * math.sin(pose.yaw),
                      pose.yaw)
    yaw_end = pose.yaw + angular * dt
    radius = linear / angular
    return Pose2D(pose.x + radius * (math.sin(yaw_end) - math.sin(pose.yaw)),
                  pose.y - radius * (math.cos(yaw_end) - math.cos(pose.yaw)),
                  wrap_angle(yaw_end))


def _saturate(value, limit):
    return max(-limit, min(limit, value)) if limit > 0 else value


def _ramp(current, desired, dt, max_accel):
    return ramp_toward(current, desired, dt, max_accel, max_accel) if max_accel > 0 else desired


class DiffDriveSimulator:
    def __init__(self, params=None, start_time=0.0, initial_pose=None):
        self.params = params or DiffDriveParams()
        self.reset(initial_pose or self.params.initial_pose, start_time)

    def reset(self, pose, time):
        """Robot standing at `pose` at `time`, with no command."""
        self.pose = pose
        self.time = time
        self.linear = 0.0
        self.angular = 0.0
        self._command = (0.0, 0.0)
        self._command_time = None

    def set_command(self, linear, angular, time):
        """A cmd_vel received at `time`. Non-finite values raise ValueError (the command is ignored)."""
        if not (math.isfinite(linear) and math.isfinite(angular)):
            raise ValueError(f"velocity command ({linear}, {angular}) is not finite")
        self._command = (_saturate(linear, self.params.max_linear_speed),
                         _saturate(angular, self.params.max_angular_speed))
        self._command_time = time

    def command_active(self, time):
        return self._command_time is not None and time - self._command_time < self.params.cmd_timeout

    def advance(self, now):
        """Integrates the motion up to `now` (no-op when `now` is not after the current time)."""
        while self.time < now:
            step_end = min(self.time + self.params.max_substep, now)
            if self._command_time is not None:
                # End the sub-step where the command times out, so the stop happens on time.
                expiry = self._command_time + self.params.cmd_timeout
                if self.time < expiry < step_end:
                    step_end = expiry
            dt = step_end - self.time
            target = self._command if self.command_active(self.time) else (0.0, 0.0)
            linear = _ramp(self.linear, target[0], dt, self.params.max_linear_accel)
            angular = _ramp(self.angular, target[1], dt, self.params.max_angular_accel)
            # An instant base drives the new velocity for the whole sub-step; a ramping one the mean
            # of both ends (exact for a linear ramp at w = 0, close enough for 10 ms sub-steps).
            mean_linear = 0.5 * (self.linear + linear) if self.params.max_linear_accel > 0 else linear
            mean_angular = 0.5 * (self.angular + angular) if self.params.max_angular_accel > 0 else angular
            self.pose = integrate_arc(self.pose, mean_linear, mean_angular, dt)
            self.linear, self.angular = linear, angular
            self.time = step_end
        return self.pose
