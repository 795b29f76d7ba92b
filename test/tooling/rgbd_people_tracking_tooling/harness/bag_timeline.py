"""A ROS 1 bag played slower or faster on its own clock: `stretch_timeline` writes a copy whose record
times and message stamps are `factor` times as far from its first message as in the original.

The fakenect test plays a scenario at a third of its speed, so its people walk a third as fast per
second of stamp and the tracker's time constants (occluded_after, the motion model's noise) meet
them differently; the offline reference for it is the same bag on the same slowed timeline. Stamps
are patched in the serialized bytes (rosbags needs no message definitions for that): the Header of
sensor_msgs / stereo_msgs messages (uint32 seq, then the stamp) and each transform of a
tf2_msgs/TFMessage. Other messages keep their bytes, only their record time moves."""
import struct
from pathlib import Path

NS = 1_000_000_000


def _stretched(ns, origin, factor):
    return ns if ns == 0 else origin + int(round((ns - origin) * factor))


def _patch_stamp(buffer, offset, origin, factor):
    sec, nsec = struct.unpack_from('<II', buffer, offset)
    ns = _stretched(sec * NS + nsec, origin, factor)
    struct.pack_into('<II', buffer, offset, ns // NS, ns % NS)


def _patch_tf(buffer, origin, factor):
    (count,), position = struct.unpack_from('<I', buffer, 0), 4
    for _ in range(count):
        _patch_stamp(buffer, position + 4, origin, factor)  # header: seq, stamp, frame_id
        position += 12
        for _ in range(2):  # header.frame_id, child_frame_id
            (length,) = struct.unpack_from('<I', buffer, position)
            position += 4 + length
        position += 7 * 8  # translation, rotation


def stretch_timeline(source, destination, factor):
    """Writes `destination`, the bag `source` with its timeline stretched by `factor` (> 0)."""
    from rosbags.rosbag1 import Reader, Writer
    if not factor > 0:
        raise ValueError(f'factor must be > 0, got {factor!r}')
    with Reader(Path(source)) as reader, Writer(Path(destination)) as writer:
        connections = {c.id: writer.add_connection(c.topic, c.msgtype, msgdef=c.msgdef.data, md5sum=c.digest)
                       for c in reader.connections}
        origin = None
        for connection, time_ns, raw in reader.messages():
            origin = time_ns if origin is None else origin
            buffer = bytearray(raw)
            if connection.msgtype == 'tf2_msgs/msg/TFMessage':
                _patch_tf(buffer, origin, factor)
            elif connection.msgtype.startswith(('sensor_msgs/', 'stereo_msgs/')):
                _patch_stamp(buffer, 4, origin, factor)
            writer.write(connections[connection.id], _stretched(time_ns, origin, factor), bytes(buffer))
