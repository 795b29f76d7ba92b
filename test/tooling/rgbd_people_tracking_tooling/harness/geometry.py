"""Rigid transforms, the pinhole camera model and the robot/sensor frames of the renderer.

Conventions (architecture.md): the fixed frame `odom` and `base_link` have z up with z = 0 on the
floor; a sensor's `<cam>_link` is x forward, y left, z up; its `<cam>_rgb_optical_frame` is x right,
y down, z forward. A transform T_a_b (4x4) maps points from frame b into frame a.
"""
import math
from dataclasses import dataclass

import numpy as np

# Kinect v1 RGB intrinsics at 640x480 (synthetic-data.md).
KINECT_FX = 525.0
KINECT_FY = 525.0
KINECT_CX = 319.5
KINECT_CY = 239.5
KINECT_WIDTH = 640
KINECT_HEIGHT = 480

# Depth image subsampling of the sensor per resolution name (the RGB image is always VGA).
DEPTH_DECIMATION = {'vga': 1, 'qvga': 2, 'qqvga': 4}

# <cam>_link (x forward, y left, z up) -> optical frame (x right, y down, z forward).
R_LINK_OPTICAL = np.array([[0.0, 0.0, 1.0],
                           [-1.0, 0.0, 0.0],
                           [0.0, -1.0, 0.0]])


def rot_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def make_transform(rotation, translation):
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = translation
    return transform


def invert_transform(transform):
    rotation = transform[:3, :3]
    return make_transform(rotation.T, -rotation.T @ transform[:3, 3])


def base_pose_transform(x, y, yaw):
    """T_odom_base for a planar robot pose."""
    return make_transform(rot_z(yaw), (x, y, 0.0))


def quaternion_from_matrix(rotation):
    """(x, y, z, w) unit quaternion of a rotation matrix (w >= 0)."""
    m = rotation
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        w, x, y, z = 0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s
    quat = np.array([x, y, z, w])
    quat /= np.linalg.norm(quat)
    return quat if quat[3] >= 0.0 else -quat


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera: image size and intrinsics; pixel (u, v) has its centre at (u, v)."""
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def matrix(self):
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def decimated(self, factor):
        """The camera of an image subsampled as image[::factor, ::factor] (K scaled by 1/factor)."""
        if factor == 1:
            return self
        return CameraModel(self.width // factor, self.height // factor, self.fx / factor,
                           self.fy / factor, self.cx / factor, self.cy / factor)

    def project(self, points):
        """Optical-frame points (N, 3) -> pixel coordinates (N, 2); points must have z > 0."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        u = self.fx * points[:, 0] / points[:, 2] + self.cx
        v = self.fy * points[:, 1] / points[:, 2] + self.cy
        return np.stack([u, v], axis=1)


def kinect_rgb_camera(orientation='landscape'):
    """Kinect v1 RGB camera; `portrait` is the sensor turned on its side, images delivered upright."""
    if orientation == 'portrait':
        return CameraModel(KINECT_HEIGHT, KINECT_WIDTH, KINECT_FX, KINECT_FY, KINECT_CY, KINECT_CX)
    return CameraModel(KINECT_WIDTH, KINECT_HEIGHT, KINECT_FX, KINECT_FY, KINECT_CX, KINECT_CY)


def mount_transforms(x, y, z, yaw, tilt, roll=0.0):
    """(T_base_link, T_link_optical) of a sensor mounted at (x, y, z) on the base, turned by yaw
    (left positive), tilted down by `tilt` (positive looks at the floor) and rolled about its
    forward axis by `roll` (radians)."""
    t_base_link = make_transform(rot_z(yaw) @ rot_y(tilt) @ rot_x(roll), (x, y, z))
    t_link_optical = make_transform(R_LINK_OPTICAL, (0.0, 0.0, 0.0))
    return t_base_link, t_link_optical
