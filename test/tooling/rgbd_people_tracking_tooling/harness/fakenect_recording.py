"""A rendered scenario as a fakenect recording, the directory libfreenect's `fakenect-record` writes
and its fakenect library replays (libfreenect fakenect/record.c, fakenect.c):

    INDEX.txt          one file name a line, in playback order
    d-TIME-TICKS.pgm   "P5 640 480 65535\\n" + 640x480 uint16 11-bit raw disparity, host byte order
    r-TIME-TICKS.ppm   "P6 640 480 255\\n" + 640x480 RGB bytes

TIME is seconds (fakenect sleeps the differences between lines), TICKS the device's clock. Debian's
fakenect (0.5.3) replays the depth in the 11-bit mode only, so depth is written as raw disparity with
the model of include/rgbd_people_tracking/kinect/kinect_depth.h, z = 8 b f / (offset - raw). The
renderer's Kinect model (harness/kinect.py) quantises disparity to 1/8 pixel with f = 525 and
b = 0.075 m, so with those (RENDERER_DISPARITY) the rendered depth maps to whole raw values: the
recording holds exactly the rendered depth. The driver needs the same model (its ~disparity_* params).
"""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .kinect import BASELINE, FOCAL_VGA

WIDTH, HEIGHT = 640, 480
NO_READING = 2047
DEVICE_CLOCK_HZ = 60e6   # the Kinect's frame timestamps count a 60 MHz clock


@dataclass(frozen=True)
class DisparityModel:
    baseline: float = 0.075
    focal: float = 580.0
    offset: float = 1090.0

    def raw(self, depth):
        """Raw 11-bit disparities (uint16) of depths in metres; NaN, <= 0 or unrepresentable -> 2047."""
        depth = np.asarray(depth, dtype=np.float64)
        with np.errstate(divide='ignore', invalid='ignore'):
            raw = np.round(self.offset - 8.0 * self.baseline * self.focal / depth)
        valid = np.isfinite(depth) & (depth > 0) & (raw >= 0) & (raw < min(NO_READING, self.offset))
        return np.where(valid, raw, NO_READING).astype(np.uint16)

    def depth(self, raw):
        """Metres of raw disparities; 0 where there is no reading."""
        raw = np.asarray(raw, dtype=np.float64)
        valid = (raw < NO_READING) & (raw < self.offset)
        with np.errstate(divide='ignore'):
            return np.where(valid, 8.0 * self.baseline * self.focal / (self.offset - raw), 0.0)

    def driver_params(self):
        """The kinect_driver nodelet's private parameters for this model."""
        return {'disparity_baseline': self.baseline, 'disparity_focal': self.focal, 'disparity_offset': self.offset}


RENDERER_DISPARITY = DisparityModel(baseline=BASELINE, focal=FOCAL_VGA)


class FakenectRecording:
    """Writes frames into `directory` (created); use as a context manager, or close()."""

    def __init__(self, directory, disparity=RENDERER_DISPARITY, start_time=1000.0):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.disparity = disparity
        self.start_time = start_time
        self._index = open(self.directory / 'INDEX.txt', 'w')

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        self._index.close()

    def _write(self, kind, t, header, payload):
        name = self._name(kind, t, 'pgm' if kind == 'd' else 'ppm')
        with open(self.directory / name, 'wb') as out:
            out.write(header)
            out.write(payload)
        self._index.write(name + '\n')
        return name

    def repeat(self, names, t):
        """The files `names` (from write()) again at time t, as symbolic links to them."""
        for name in names:
            kind, _, rest = name.partition('-')
            link = self._name(kind, t, rest.rpartition('.')[2])
            (self.directory / link).symlink_to(name)
            self._index.write(link + '\n')

    def _name(self, kind, t, extension):
        ticks = int(round(t * DEVICE_CLOCK_HZ)) & 0xFFFFFFFF
        return f'{kind}-{self.start_time + t:f}-{ticks}.{extension}'

    def write(self, t, rgb_bgr, depth_metres):
        """One frame at time t: a BGR image and its depth (metres, NaN = none), both 640x480; returns
        the names of the files written."""
        if rgb_bgr.shape[:2] != (HEIGHT, WIDTH) or depth_metres.shape != (HEIGHT, WIDTH):
            raise ValueError(f'fakenect frames are {WIDTH}x{HEIGHT}; got RGB {rgb_bgr.shape[1]}x{rgb_bgr.shape[0]}, '
                             f'depth {depth_metres.shape[1]}x{depth_metres.shape[0]} (render at vga)')
        raw = self.disparity.raw(depth_metres)
        rgb = np.ascontiguousarray(rgb_bgr[..., ::-1], dtype=np.uint8)
        return [self._write('d', t, f'P5 {WIDTH} {HEIGHT} 65535\n'.encode(), raw.astype('=u2').tobytes()),
                self._write('r', t, f'P6 {WIDTH} {HEIGHT} 255\n'.encode(), rgb.tobytes())]


def read_depth_frame(path):
    """The raw disparities of a d-*.pgm file (for checks)."""
    data = Path(path).read_bytes()
    header_end = data.index(b'\n') + 1
    return np.frombuffer(data[header_end:], dtype='=u2').reshape(HEIGHT, WIDTH)


def scenario_bag_frames(bag_path, camera='camera'):
    """(t seconds from the first frame, BGR image, depth metres) of a rendered scenario's bag, in
    order: its RGB image and registered depth image (32FC1) per frame; depth coarser than the RGB
    image (the renderer's qvga/qqvga) is repeated up to it, each depth value standing for its block."""
    from .evaluate import _stamp_ns, image_to_bgr, make_typestore, open_bag
    store = make_typestore()
    rgb_topic, depth_topic = f'/{camera}/rgb/image_color', f'/{camera}/depth_registered/image_raw'
    images, depths = {}, {}
    with open_bag(bag_path) as reader:
        connections = [c for c in reader.connections if c.topic in (rgb_topic, depth_topic)]
        for connection, _, data in reader.messages(connections=connections):
            message = store.deserialize_ros1(data, connection.msgtype)
            stamp = _stamp_ns(message.header.stamp)
            if connection.topic == rgb_topic:
                images[stamp] = image_to_bgr(message)
            else:
                if message.encoding != '32FC1':
                    raise ValueError(f'{bag_path}: {depth_topic} is {message.encoding}, not 32FC1')
                depths[stamp] = np.frombuffer(bytes(message.data), dtype='<f4').reshape(message.height, message.width)
    stamps = sorted(set(images) & set(depths))
    if not stamps:
        raise ValueError(f'{bag_path}: no frame with both {rgb_topic} and {depth_topic}')
    for stamp in stamps:
        rgb, depth = images[stamp], depths[stamp]
        factor = rgb.shape[0] // depth.shape[0]
        if factor > 1:
            depth = np.repeat(np.repeat(depth, factor, axis=0), factor, axis=1)
        yield (stamp - stamps[0]) * 1e-9, rgb, depth


def write_recording_from_bag(bag_path, directory, slowdown=1.0, lead_in=0.0, disparity=RENDERER_DISPARITY):
    """A scenario bag as a fakenect recording in `directory`, played `slowdown` times slower than
    the scenario. With `lead_in` > 0 s the first frame is shown that long before the scenario starts
    (for a graph still coming up; links to one copy of it). Returns (scenario frames, frames in all)."""
    period = slowdown / 30.0
    frames = lead_in_frames = 0
    with FakenectRecording(directory, disparity) as recording:
        for t, rgb, depth in scenario_bag_frames(bag_path):
            if frames == 0 and lead_in > 0:
                first = recording.write(0.0, rgb, depth)
                lead_in_frames = max(1, int(lead_in / period))
                for k in range(1, lead_in_frames):
                    recording.repeat(first, k * period)
            recording.write(lead_in + t * slowdown, rgb, depth)
            frames += 1
    return frames, frames + lead_in_frames
