"""ROS 1 messages (genpy classes, no rospy or master) of a rendered Frame, laid out as in the bags.

The synthetic sensor publishes these; the bag writer (bag_writer.py) writes the same messages with
`rosbags`. Both take the point layout from `pack_cloud_xyzrgb`, and test_synthetic_sensor.py checks
that the serialized bytes are identical, so a closed-loop run sees exactly what a bag replay sees.
"""
import numpy as np
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image, PointCloud2, PointField
from std_msgs.msg import Header

from .bag_writer import BASE_FRAME, pack_cloud_xyzrgb
from .geometry import quaternion_from_matrix

# pack_cloud_xyzrgb's layout: PCL PointXYZRGB (x y z pad rgb pad pad pad), float32 fields.
CLOUD_FIELDS = (('x', 0), ('y', 4), ('z', 8), ('rgb', 16))
CLOUD_POINT_STEP = 32


def header(stamp, frame_id, seq=0):
    """std_msgs/Header; `stamp` is a genpy/rospy Time."""
    return Header(seq=seq, stamp=stamp, frame_id=frame_id)


def transform(stamp, parent, child, matrix):
    """geometry_msgs/TransformStamped of the 4x4 `matrix` (child frame -> parent frame)."""
    message = TransformStamped(header=header(stamp, parent), child_frame_id=child)
    q = quaternion_from_matrix(matrix[:3, :3])
    p = matrix[:3, 3]
    t = message.transform
    t.translation.x, t.translation.y, t.translation.z = (float(v) for v in p)
    t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w = (float(v) for v in q)
    return message


def static_transforms(sensors, stamp):
    """base_link -> <cam>_link -> <cam>_rgb_optical_frame for every sensor, as written to /tf_static."""
    transforms = []
    for sensor in sensors:
        transforms.append(transform(stamp, BASE_FRAME, sensor.link_frame, sensor.t_base_link))
        transforms.append(transform(stamp, sensor.link_frame, sensor.optical_frame, sensor.t_link_optical))
    return transforms


def camera_info(message_header, camera):
    """sensor_msgs/CameraInfo of a distortion-free CameraModel."""
    K = camera.matrix
    P = np.zeros((3, 4))
    P[:, :3] = K
    return CameraInfo(header=message_header, height=camera.height, width=camera.width,
                      distortion_model='plumb_bob', D=[0.0] * 5, K=[float(v) for v in K.ravel()],
                      R=[float(v) for v in np.eye(3).ravel()], P=[float(v) for v in P.ravel()])


def image(message_header, array, encoding):
    """sensor_msgs/Image of a (H, W) or (H, W, C) array."""
    array = np.ascontiguousarray(array)
    height, width = array.shape[:2]
    return Image(header=message_header, height=height, width=width, encoding=encoding, is_bigendian=0,
                 step=array.strides[0], data=array.tobytes())


def organized_cloud(message_header, frame):
    """sensor_msgs/PointCloud2 of the frame's depth, coloured from its RGB image at the depth resolution."""
    depth = frame.depth
    k = frame.rgb.shape[0] // depth.shape[0]
    small_rgb = frame.rgb[::k, ::k] if k > 1 else frame.rgb
    height, width = depth.shape
    fields = [PointField(name=name, offset=offset, datatype=PointField.FLOAT32, count=1)
              for name, offset in CLOUD_FIELDS]
    return PointCloud2(header=message_header, height=height, width=width, fields=fields, is_bigendian=False,
                       point_step=CLOUD_POINT_STEP, row_step=CLOUD_POINT_STEP * width,
                       data=pack_cloud_xyzrgb(depth, small_rgb, frame.depth_camera).tobytes(), is_dense=False)


def depth_image(message_header, frame):
    """sensor_msgs/Image 32FC1 (metres, NaN missing) at the depth resolution."""
    return image(message_header, frame.depth.astype('<f4'), '32FC1')
