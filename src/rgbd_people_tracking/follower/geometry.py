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
