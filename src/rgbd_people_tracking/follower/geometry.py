"""Planar geometry shared by the follower and the simulator: robot poses and frame changes.

Both the fixed frame (`odom`) and `base_link` have z up, so everything the follower needs lives on
the floor plane: a pose is (x, y, yaw) and a person is a point with a velocity.
"""
import math
from dataclasses import dataclass


def wrap_angle(angle):
    """Angle in radians mapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def yaw_from_quaternion(x, y, z, w):
    """Rotation about z of a quaternion (roll and pitch, if any, are ignored)."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw):
    """(x, y, z, w) of a rotation by yaw about z."""
    return 0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)


@dataclass(frozen=True)
class Pose2D:
    """Pose of the robot base in the fixed frame: position in metres, heading in radians."""
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    def point_to_local(self, px, py):
        """A fixed-frame point expressed in this pose's frame (x forward, y left)."""
        dx, dy = px - self.x, py - self.y
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return c * dx + s * dy, -s * dx + c * dy

    def vector_to_local(self, vx, vy):
        """A fixed-frame vector (e.g. a velocity) expressed in this pose's frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return c * vx + s * vy, -s * vx + c * vy

    def point_to_fixed(self, lx, ly):
        """A point given in this pose's frame expressed in the fixed frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return self.x + c * lx - s * ly, self.y + s * lx + c * ly


MAX_ABS_ROBOT_POSITION = 1.0e5  # m: a robot pose farther from the fixed frame's origin is corrupt


def pose_from_transform(tx, ty, qx, qy, qz, qw):
    """(Pose2D, None) from a transform's translation and rotation, or (None, problem) when a number
    is not finite, the translation is absurd or the quaternion is not a rotation."""
    values = {"translation.x": tx, "translation.y": ty, "rotation.x": qx, "rotation.y": qy,
              "rotation.z": qz, "rotation.w": qw}
    for name, value in values.items():
        if not math.isfinite(value):
            return None, f"{name} is not finite ({value})"
    for name in ("translation.x", "translation.y"):
        if abs(values[name]) > MAX_ABS_ROBOT_POSITION:
            return None, f"{name} = {values[name]:g} is absurd (more than {MAX_ABS_ROBOT_POSITION:g} m)"
    norm = math.hypot(qx, qy, qz, qw)  # no overflow for huge components
    if not 0.5 < norm < 2.0:
        return None, f"the rotation quaternion has norm {norm:g}, not 1"
    return Pose2D(tx, ty, yaw_from_quaternion(qx / norm, qy / norm, qz / norm, qw / norm)), None
