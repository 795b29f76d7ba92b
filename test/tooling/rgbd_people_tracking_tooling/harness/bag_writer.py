"""Writes rendered frames as a ROS 1 bag with `rosbags` (no ROS master), plus the ground-truth files.

Per sensor namespace <cam>, each frame writes, in this order and all with one header stamp and
header.seq = the frame's 1-based global RGB index:
    /tf                              tf2_msgs/TFMessage  odom -> base_link (the robot's odometry)
    <cam>/rgb/camera_info            sensor_msgs/CameraInfo (VGA)
    <cam>/rgb/image_color            sensor_msgs/Image bgr8
    <cam>/rgb/image_color/compressed sensor_msgs/CompressedImage jpeg
    <cam>/depth_registered/points    sensor_msgs/PointCloud2, organized, x y z rgb float32 at offsets
                                     0 4 8 16, point_step 32 (PCL PointXYZRGB, as the openni driver), NaN missing
    <cam>/depth_registered/camera_info   sensor_msgs/CameraInfo at the depth resolution
    <cam>/depth_registered/image_raw     sensor_msgs/Image 32FC1 metres, NaN missing
    /ground_truth                    rgbd_people_tracking/TrackArray, the people in this frame's image
Images, clouds and camera_info are in <cam>_rgb_optical_frame. /tf_static (latched) is written once
first: base_link -> <cam>_link -> <cam>_rgb_optical_frame for every sensor.

Files beside the bag:
    NAME.gt.txt      frame,id,bb_left,bb_top,bb_width,bb_height,visibility,x,y,z (architecture.md)
    NAME.frames.txt  frame,sensor,optical_frame,stamp: which sensor and stamp (sec.nsec) each frame
                     index is; mot_files.read_frames_file reads it
"""
from pathlib import Path

import cv2
import numpy as np
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

from .geometry import base_pose_transform, quaternion_from_matrix

FIXED_FRAME = 'odom'
BASE_FRAME = 'base_link'
GROUND_TRUTH_TOPIC = '/ground_truth'


def package_msg_dir():
    """The package's msg/ folder: at the root of a source or devel checkout, else from rospkg."""
    for parent in Path(__file__).resolve().parents:
        if (parent / 'msg' / 'TrackArray.msg').is_file():
            return parent / 'msg'
    try:
        import rospkg
        return Path(rospkg.RosPack().get_path('rgbd_people_tracking')) / 'msg'
    except Exception:   # rospkg missing or the package not on ROS_PACKAGE_PATH
        return Path(__file__).resolve().parents[4] / 'msg'


TRACK_VISIBLE, TRACK_OCCLUDED = 1, 2
JPEG_QUALITY = 90


def make_typestore(msg_dir=None):
    """ROS 1 Noetic types plus tf2_msgs/TFMessage and this package's messages."""
    msg_dir = package_msg_dir() if msg_dir is None else msg_dir
    typestore = get_typestore(Stores.ROS1_NOETIC)
    types = {}
    types.update(get_types_from_msg('geometry_msgs/TransformStamped[] transforms', 'tf2_msgs/msg/TFMessage'))
    for name in ('Track', 'TrackArray', 'Detection', 'DetectionArray'):
        path = Path(msg_dir) / f'{name}.msg'
        if path.is_file():
            types.update(get_types_from_msg(path.read_text(), f'rgbd_people_tracking/msg/{name}'))
    if 'rgbd_people_tracking/msg/TrackArray' not in types:
        raise FileNotFoundError(f'{msg_dir}: Track.msg and TrackArray.msg are needed for /ground_truth')
    typestore.register(types)
    return typestore


def split_stamp(stamp_ns):
    return int(stamp_ns // 1_000_000_000), int(stamp_ns % 1_000_000_000)


def format_stamp(stamp_ns):
    sec, nsec = split_stamp(stamp_ns)
    return f'{sec}.{nsec:09d}'


def pack_cloud_xyzrgb(depth, rgb, camera):
    """Organized PCL-style XYZRGB bytes (point_step 32): x y z 1 rgb pad pad pad as float32."""
    height, width = depth.shape
    xs = ((np.arange(width) - camera.cx) / camera.fx).astype(np.float32)
    ys = ((np.arange(height) - camera.cy) / camera.fy).astype(np.float32)
    points = np.zeros((height, width, 8), dtype=np.float32)
    points[..., 0] = xs[None, :] * depth
    points[..., 1] = ys[:, None] * depth
    points[..., 2] = depth
    points[..., 3] = 1.0
    b, g, r = (rgb[..., k].astype(np.uint32) for k in range(3))
    points[..., 4] = ((r << 16) | (g << 8) | b).view(np.float32)
    return points.reshape(-1).view(np.uint8)


class ScenarioBagWriter:
    """Context manager: `with ScenarioBagWriter(path, sensors) as bag: bag.write_frame(...)`."""

    def __init__(self, path, sensors, compression=None):
        self.path = Path(path)
        self.sensors = sensors
        self.types = make_typestore()
        self.writer = Writer(self.path)
        if compression:
            self.writer.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
        self.connections = {}
        self.counts = {}

    def __enter__(self):
        if self.path.exists():
            self.path.unlink()
        self.writer.open()
        add = self._add
        add('/tf_static', 'tf2_msgs/msg/TFMessage', latching=1)
        add('/tf', 'tf2_msgs/msg/TFMessage')
        for sensor in self.sensors:
            ns = sensor.name
            add(f'/{ns}/rgb/camera_info', 'sensor_msgs/msg/CameraInfo')
            add(f'/{ns}/rgb/image_color', 'sensor_msgs/msg/Image')
            add(f'/{ns}/rgb/image_color/compressed', 'sensor_msgs/msg/CompressedImage')
            add(f'/{ns}/depth_registered/points', 'sensor_msgs/msg/PointCloud2')
            add(f'/{ns}/depth_registered/camera_info', 'sensor_msgs/msg/CameraInfo')
            add(f'/{ns}/depth_registered/image_raw', 'sensor_msgs/msg/Image')
        add(GROUND_TRUTH_TOPIC, 'rgbd_people_tracking/msg/TrackArray')
        return self

    def __exit__(self, *exc):
        self.writer.close()

    def _add(self, topic, msgtype, latching=None):
        self.connections[topic] = self.writer.add_connection(topic, msgtype, typestore=self.types,
                                                             latching=latching)
        self.counts[topic] = 0

    def _write(self, topic, stamp_ns, message):
        connection = self.connections[topic]
        self.writer.write(connection, int(stamp_ns), self.types.serialize_ros1(message, connection.msgtype))
        self.counts[topic] += 1

    # message builders
    def _header(self, seq, stamp_ns, frame_id):
        T = self.types.types
        sec, nsec = split_stamp(stamp_ns)
        return T['std_msgs/msg/Header'](seq=seq, stamp=T['builtin_interfaces/msg/Time'](sec=sec, nanosec=nsec),
                                        frame_id=frame_id)

    def _transform(self, stamp_ns, parent, child, matrix):
        T = self.types.types
        q = quaternion_from_matrix(matrix[:3, :3])
        p = matrix[:3, 3]
        return T['geometry_msgs/msg/TransformStamped'](
            header=self._header(0, stamp_ns, parent), child_frame_id=child,
            transform=T['geometry_msgs/msg/Transform'](
                translation=T['geometry_msgs/msg/Vector3'](x=float(p[0]), y=float(p[1]), z=float(p[2])),
                rotation=T['geometry_msgs/msg/Quaternion'](x=float(q[0]), y=float(q[1]), z=float(q[2]),
                                                           w=float(q[3]))))

    def _camera_info(self, header, camera):
        T = self.types.types
        K = camera.matrix
        P = np.zeros((3, 4))
        P[:, :3] = K
        return T['sensor_msgs/msg/CameraInfo'](
            header=header, height=camera.height, width=camera.width, distortion_model='plumb_bob',
            D=np.zeros(5), K=K.ravel(), R=np.eye(3).ravel(), P=P.ravel(), binning_x=0, binning_y=0,
            roi=T['sensor_msgs/msg/RegionOfInterest'](x_offset=0, y_offset=0, height=0, width=0,
                                                      do_rectify=False))

    def _image(self, header, array, encoding):
        T = self.types.types
        array = np.ascontiguousarray(array)
        height, width = array.shape[:2]
        return T['sensor_msgs/msg/Image'](header=header, height=height, width=width, encoding=encoding,
                                          is_bigendian=0, step=array.strides[0],
                                          data=array.reshape(-1).view(np.uint8))

    def write_static_transforms(self, stamp_ns):
        T = self.types.types
        transforms = []
        for sensor in self.sensors:
            transforms.append(self._transform(stamp_ns, BASE_FRAME, sensor.link_frame, sensor.t_base_link))
            transforms.append(self._transform(stamp_ns, sensor.link_frame, sensor.optical_frame,
                                              sensor.t_link_optical))
        self._write('/tf_static', stamp_ns, T['tf2_msgs/msg/TFMessage'](transforms=transforms))

    def write_frame(self, frame, sensor, seq, stamp_ns, person_ages):
        T = self.types.types
        odom = self._transform(stamp_ns, FIXED_FRAME, BASE_FRAME, base_pose_transform(*frame.base_pose))
        self._write('/tf', stamp_ns, T['tf2_msgs/msg/TFMessage'](transforms=[odom]))
        ns = sensor.name
        header = self._header(seq, stamp_ns, sensor.optical_frame)
        self._write(f'/{ns}/rgb/camera_info', stamp_ns, self._camera_info(header, frame.rgb_camera))
        self._write(f'/{ns}/rgb/image_color', stamp_ns, self._image(header, frame.rgb, 'bgr8'))
        ok, jpeg = cv2.imencode('.jpg', frame.rgb, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
        if not ok:
            raise RuntimeError('JPEG encoding failed')
        self._write(f'/{ns}/rgb/image_color/compressed', stamp_ns,
                    T['sensor_msgs/msg/CompressedImage'](header=header, format='jpeg',
                                                         data=jpeg.reshape(-1)))
        depth = frame.depth
        k = frame.rgb.shape[0] // depth.shape[0]
        small_rgb = frame.rgb[::k, ::k] if k > 1 else frame.rgb
        fields = [T['sensor_msgs/msg/PointField'](name=name, offset=offset, datatype=7, count=1)
                  for name, offset in (('x', 0), ('y', 4), ('z', 8), ('rgb', 16))]
        height, width = depth.shape
        cloud = T['sensor_msgs/msg/PointCloud2'](
            header=header, height=height, width=width, fields=fields, is_bigendian=False, point_step=32,
            row_step=32 * width, data=pack_cloud_xyzrgb(depth, small_rgb, frame.depth_camera), is_dense=False)
        self._write(f'/{ns}/depth_registered/points', stamp_ns, cloud)
        self._write(f'/{ns}/depth_registered/camera_info', stamp_ns, self._camera_info(header, frame.depth_camera))
        self._write(f'/{ns}/depth_registered/image_raw', stamp_ns, self._image(header, depth.astype('<f4'), '32FC1'))
        self._write(GROUND_TRUTH_TOPIC, stamp_ns, self._ground_truth(frame, sensor, seq, stamp_ns, person_ages))

    def _ground_truth(self, frame, sensor, seq, stamp_ns, person_ages):
        T = self.types.types
        tracks = []
        for person in frame.people:
            left, top, width, height = person.box
            x0, y0 = int(round(left)), int(round(top))
            box = T['sensor_msgs/msg/RegionOfInterest'](
                x_offset=x0, y_offset=y0, width=max(0, int(round(left + width)) - x0),
                height=max(0, int(round(top + height)) - y0), do_rectify=False)
            tracks.append(T['rgbd_people_tracking/msg/Track'](
                id=person.id, state=TRACK_VISIBLE if person.visibility > 0 else TRACK_OCCLUDED,
                position=T['geometry_msgs/msg/Point'](x=person.floor_point[0], y=person.floor_point[1], z=0.0),
                velocity=T['geometry_msgs/msg/Vector3'](x=person.velocity[0], y=person.velocity[1], z=0.0),
                covariance=np.zeros(16), height=person.height, age=float(person_ages.get(person.id, 0.0)),
                time_since_detection=0.0, confidence=person.visibility, has_box=True, truncated=top <= 0.0,
                box_predicted=False,
                sensor_frame=sensor.optical_frame, box=box))
        return T['rgbd_people_tracking/msg/TrackArray'](header=self._header(seq, stamp_ns, FIXED_FRAME),
                                                        tracks=tracks)


def ground_truth_lines(frame_index, people):
    """Lines of NAME.gt.txt for one RGB frame."""
    return [f'{frame_index},{p.id},{p.box[0]:.2f},{p.box[1]:.2f},{p.box[2]:.2f},{p.box[3]:.2f},'
            f'{p.visibility:.4f},{p.floor_point[0]:.4f},{p.floor_point[1]:.4f},{p.floor_point[2]:.4f}'
            for p in people]


FRAMES_HEADER = '# frame,sensor,optical_frame,stamp'


def frame_index_line(frame_index, sensor, stamp_ns):
    return f'{frame_index},{sensor.name},{sensor.optical_frame},{format_stamp(stamp_ns)}'
