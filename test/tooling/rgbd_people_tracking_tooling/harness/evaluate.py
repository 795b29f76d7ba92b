"""`evaluate_tracks`: CLEAR MOT of tracker output against ground truth, as the paper's Table 3.

    evaluate_tracks GT.gt.txt TRACKS.tracks.txt [--name NAME] [--out DIR] [--images BAG]
    evaluate_tracks --pair A.gt.txt A.tracks.txt --pair B.gt.txt B.tracks.txt --out DIR

TRACKS may also be a bag recorded from a tracker run (`/tracker/results`, TrackArray); it is turned
into a tracks file with the NAME.frames.txt written beside the ground truth (see tracks_from_bag).
Prints a markdown table (one row per sequence, plus a total row for several) and, with --out, writes
NAME_trajectories.png, NAME_errors.png, NAME_frames.png (with --images) and metrics.json there.

Also here, importable without ROS: reading recorded TrackArray bags with rosbags (tracks_from_bag,
convert_bag_to_tracks_file) and RGB frames from a scenario bag (BagImageSource).
"""
import argparse
import bisect
import contextlib
import json
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import clear_mot, mot_files

TRACK_ARRAY_TYPE = 'rgbd_people_tracking/msg/TrackArray'
DEFAULT_TRACKS_TOPIC = '/tracker/results'
DEFAULT_STAMP_TOLERANCE = 0.001  # seconds; frames are 33 ms apart at 30 Hz
IMAGE_TOPIC_SUFFIX = 'rgb/image_color'


# --- message types -------------------------------------------------------------------------------

def package_msg_dir():
    """The package's msg/ folder: at the root of the source tree, else where rospkg finds the package."""
    source_tree_msg = Path(__file__).resolve().parents[4] / 'msg'
    if (source_tree_msg / 'TrackArray.msg').is_file():
        return source_tree_msg
    try:
        import rospkg
        installed = Path(rospkg.RosPack().get_path('rgbd_people_tracking')) / 'msg'
    except Exception:  # rospkg missing or the package not on ROS_PACKAGE_PATH
        installed = None
    if installed is not None and (installed / 'TrackArray.msg').is_file():
        return installed
    raise FileNotFoundError(f'cannot find rgbd_people_tracking msg/TrackArray.msg (looked in {source_tree_msg} '
                            'and with rospkg); pass msg_dir')


def make_typestore(msg_dir=None):
    """A rosbags ROS 1 Noetic type store with this package's msg/*.msg types registered."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    store = get_typestore(Stores.ROS1_NOETIC)
    types = {}
    for path in sorted(Path(msg_dir or package_msg_dir()).glob('*.msg')):
        types.update(get_types_from_msg(path.read_text(encoding='utf-8'), f'rgbd_people_tracking/msg/{path.stem}'))
    store.register(types)
    return store


def _check_definition(store, connection, bag_path):
    """The bag's messages must have been written with the definition we parse them with."""
    expected = store.generate_msgdef(connection.msgtype)[1]
    if connection.digest and connection.digest != expected:
        raise ValueError(f'{bag_path}: topic {connection.topic} holds {connection.msgtype} with md5 '
                         f'{connection.digest}, but this package\'s msg/ gives {expected}; '
                         'the bag was recorded with another version of the message')


def _shortest_float32(value):
    """A float32 field as the decimal it was written as (0.1, not 0.10000000149011612)."""
    return float(str(np.float32(value)))


@contextlib.contextmanager
def open_bag(path):
    """A rosbags ROS 1 reader; an unreadable bag is a ValueError naming it."""
    from rosbags.rosbag1 import Reader, ReaderError
    try:
        reader = Reader(path)
        reader.open()
    except ReaderError as err:
        raise ValueError(f'{path}: not a readable ROS 1 bag ({err})') from None
    try:
        yield reader
    finally:
        reader.close()


def _stamp_ns(stamp):
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


# --- frame index lookup --------------------------------------------------------------------------

def namespace_of_sensor_frame(sensor_frame, namespaces):
    """The sensor namespace a tf frame belongs to: the longest namespace that equals the frame or
    prefixes it followed by '_' or '/' (`camera_rgb_optical_frame` -> `camera`); None if none does."""
    frame = sensor_frame.strip('/')
    candidates = [ns for ns in namespaces if frame == ns or frame.startswith(ns + '_') or frame.startswith(ns + '/')]
    if not candidates and len(namespaces) == 1 and not frame:
        return next(iter(namespaces))
    return max(candidates, key=len) if candidates else None


class FrameIndex:
    """(sensor namespace, stamp) -> 1-based frame index, from a NAME.frames.txt."""

    def __init__(self, frame_stamps, stamp_tolerance=DEFAULT_STAMP_TOLERANCE):
        self.frame_stamps = list(frame_stamps)
        self.tolerance_ns = int(round(stamp_tolerance * 1e9))
        self._by_namespace = {}
        for item in sorted(self.frame_stamps, key=lambda s: s.stamp_ns):
            stamps, frames = self._by_namespace.setdefault(item.namespace, ([], []))
            stamps.append(item.stamp_ns)
            frames.append(item.frame)

    @classmethod
    def from_file(cls, path, stamp_tolerance=DEFAULT_STAMP_TOLERANCE):
        return cls(mot_files.read_frames_file(path), stamp_tolerance)

    @property
    def namespaces(self):
        return set(self._by_namespace)

    def frame_of(self, namespace, stamp_ns):
        """The frame of that sensor nearest in time, if within the tolerance; else None."""
        if namespace not in self._by_namespace:
            return None
        stamps, frames = self._by_namespace[namespace]
        index = bisect.bisect_left(stamps, stamp_ns)
        nearest = min((i for i in (index - 1, index) if 0 <= i < len(stamps)),
                      key=lambda i: abs(stamps[i] - stamp_ns))
        return frames[nearest] if abs(stamps[nearest] - stamp_ns) <= self.tolerance_ns else None


def _frame_index(frames, stamp_tolerance):
    if isinstance(frames, FrameIndex):
        return frames
    if isinstance(frames, (str, os.PathLike)):
        return FrameIndex.from_file(frames, stamp_tolerance)
    return FrameIndex(frames, stamp_tolerance)


# --- tracks from a recorded bag ------------------------------------------------------------------

@dataclass
class TracksFromBag:
    """Rows of a tracks file read from a bag, and what was left out and why."""
    rows: list
    num_messages: int = 0
    num_tracks: int = 0              # Track entries in all messages
    skipped_without_box: int = 0     # has_box false or an empty box: not seen in that frame
    skipped_new: int = 0             # unconfirmed tracks (state NEW), unless include_new
    skipped_unknown_frame: int = 0   # (sensor, stamp) not in the frames file
    replaced_duplicates: int = 0     # same id in the same frame twice: the later message wins

    def summary(self):
        return (f'{self.num_messages} TrackArray messages, {self.num_tracks} tracks, {len(self.rows)} rows written; '
                f'skipped {self.skipped_without_box} without a box, {self.skipped_new} unconfirmed, '
                f'{self.skipped_unknown_frame} not matching a frame; {self.replaced_duplicates} duplicates replaced')


TRACK_STATE_NEW = 0  # rgbd_people_tracking/Track NEW


def tracks_from_messages(stamped_arrays, frames, include_new=False, stamp_tolerance=DEFAULT_STAMP_TOLERANCE):
    """Tracker output (TrackArray messages of any ROS client library) as tracks-file rows.

    stamped_arrays: (header stamp in nanoseconds, TrackArray) pairs, in arrival order.
    frames: a NAME.frames.txt path, a list of mot_files.FrameStamp, or a FrameIndex.
    A track gives a row when it has a box (the person was seen in that frame) and, unless include_new,
    is confirmed (state VISIBLE or OCCLUDED). Its frame is the one whose sensor namespace owns the
    track's sensor_frame and whose stamp equals the message's header.stamp (within stamp_tolerance s).
    The row holds the box, the confidence (visibility column) and the floor position.
    """
    index = _frame_index(frames, stamp_tolerance)
    rows_by_key = {}
    conversion = TracksFromBag(rows=[])
    for stamp, message in stamped_arrays:
        conversion.num_messages += 1
        for track in message.tracks:
            conversion.num_tracks += 1
            if not track.has_box or track.box.width == 0 or track.box.height == 0:
                conversion.skipped_without_box += 1
                continue
            if track.state == TRACK_STATE_NEW and not include_new:
                conversion.skipped_new += 1
                continue
            namespace = namespace_of_sensor_frame(track.sensor_frame, index.namespaces)
            frame = index.frame_of(namespace, stamp) if namespace is not None else None
            if frame is None:
                conversion.skipped_unknown_frame += 1
                continue
            key = (frame, int(track.id))
            conversion.replaced_duplicates += int(key in rows_by_key)
            rows_by_key[key] = mot_files.MotRow(
                frame, int(track.id), float(track.box.x_offset), float(track.box.y_offset),
                float(track.box.width), float(track.box.height), _shortest_float32(track.confidence),
                float(track.position.x), float(track.position.y), float(track.position.z))
    conversion.rows = [rows_by_key[key] for key in sorted(rows_by_key)]
    return conversion


def tracks_from_bag(bag_path, frames, topic=DEFAULT_TRACKS_TOPIC, include_new=False,
                    stamp_tolerance=DEFAULT_STAMP_TOLERANCE, msg_dir=None):
    """tracks_from_messages on the rgbd_people_tracking/TrackArray messages of `topic` in a ROS 1 bag."""
    store = make_typestore(msg_dir)
    assert store.types['rgbd_people_tracking/msg/Track'].NEW == TRACK_STATE_NEW
    with open_bag(bag_path) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        if not connections:
            track_topics = sorted({c.topic for c in reader.connections if c.msgtype == TRACK_ARRAY_TYPE})
            raise ValueError(f'{bag_path}: no topic {topic}; TrackArray topics in the bag: {track_topics or "none"}')
        for connection in connections:
            if connection.msgtype != TRACK_ARRAY_TYPE:
                raise ValueError(f'{bag_path}: topic {topic} holds {connection.msgtype}, not {TRACK_ARRAY_TYPE}')
            _check_definition(store, connection, bag_path)
        messages = (store.deserialize_ros1(raw, connection.msgtype)
                    for connection, _, raw in reader.messages(connections=connections))
        return tracks_from_messages(((_stamp_ns(m.header.stamp), m) for m in messages), frames,
                                    include_new=include_new, stamp_tolerance=stamp_tolerance)


def convert_bag_to_tracks_file(bag_path, frames_path, tracks_path, **options):
    """tracks_from_bag, written to tracks_path (NAME.tracks.txt); returns the TracksFromBag."""
    conversion = tracks_from_bag(bag_path, frames_path, **options)
    mot_files.write_mot_file(tracks_path, conversion.rows)
    return conversion


# --- RGB frames from a scenario bag --------------------------------------------------------------

def image_to_bgr(message):
    """A sensor_msgs/Image (rosbags object) as an HxWx3 uint8 BGR array."""
    channels = {'rgb8': 3, 'bgr8': 3, 'rgba8': 4, 'bgra8': 4, 'mono8': 1}
    if message.encoding not in channels:
        raise ValueError(f'unsupported image encoding {message.encoding!r}')
    depth = channels[message.encoding]
    data = np.frombuffer(bytes(message.data), dtype=np.uint8).reshape(message.height, message.step)
    pixels = data[:, :message.width * depth].reshape(message.height, message.width, depth)
    if message.encoding in ('rgb8', 'rgba8'):
        return np.ascontiguousarray(pixels[:, :, 2::-1])
    if message.encoding == 'mono8':
        return np.repeat(pixels, 3, axis=2)
    return np.ascontiguousarray(pixels[:, :, :3])


def compressed_to_bgr(message):
    import cv2
    image = cv2.imdecode(np.frombuffer(bytes(message.data), dtype=np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        raise ValueError(f'cannot decode a {message.format!r} compressed image')
    return image


class BagImageSource:
    """RGB images of a scenario bag by 1-based frame index: a callable frame -> BGR array or None.

    With frames (NAME.frames.txt), frame f is the image on /<namespace>/rgb/image_color whose
    header.stamp is frame f's stamp; without, frame f is the f-th message, in bag order, over all
    topics ending in rgb/image_color (raw Image topics, else their /compressed twins).
    Call preload(frames) first to read everything needed in one pass over the bag.
    """

    def __init__(self, bag_path, frames=None, stamp_tolerance=DEFAULT_STAMP_TOLERANCE):
        self.bag_path = bag_path
        self.index = _frame_index(frames, stamp_tolerance) if frames is not None else None
        self._images = {}

    def preload(self, frames):
        wanted = set(int(f) for f in frames) - set(self._images)
        if not wanted:
            return
        store = make_typestore()
        with open_bag(self.bag_path) as reader:
            raw = [c for c in reader.connections
                   if c.topic.endswith(IMAGE_TOPIC_SUFFIX) and c.msgtype == 'sensor_msgs/msg/Image']
            compressed = [c for c in reader.connections if c.topic.endswith(IMAGE_TOPIC_SUFFIX + '/compressed')
                          and c.msgtype == 'sensor_msgs/msg/CompressedImage']
            connections = raw or compressed
            if not connections:
                raise ValueError(f'{self.bag_path}: no */{IMAGE_TOPIC_SUFFIX} image topic')
            decode = image_to_bgr if raw else compressed_to_bgr
            for position, (connection, _, data) in enumerate(reader.messages(connections=connections), start=1):
                frame = position if self.index is None else None
                if self.index is None and frame not in wanted:
                    continue
                message = store.deserialize_ros1(data, connection.msgtype)
                if self.index is not None:
                    namespace = connection.topic.rpartition(IMAGE_TOPIC_SUFFIX)[0].strip('/')
                    frame = self.index.frame_of(namespace, _stamp_ns(message.header.stamp))
                    if frame not in wanted:
                        continue
                self._images[frame] = decode(message)
                if wanted <= set(self._images):
                    break

    def __call__(self, frame):
        if frame not in self._images:
            self.preload([frame])
        return self._images.get(frame)


# --- the command ---------------------------------------------------------------------------------

def sequence_name(gt_path):
    """NAME of NAME.gt.txt."""
    name = Path(gt_path).name
    for suffix in ('.gt.txt', '.txt'):
        if name.endswith(suffix):
            return name[:-len(suffix)]
    return name


def frames_path_beside(gt_path):
    """NAME.frames.txt next to NAME.gt.txt."""
    return Path(gt_path).with_name(sequence_name(gt_path) + '.frames.txt')


def _percent(value):
    return '-' if value is None or math.isnan(value) else f'{100 * value:.1f}'


def format_table(results, total=None):
    """A Table-3-style markdown table: one row per result, then the total row if given."""
    header = ('| sequence | MOTP % | MOTA % | FP % | FN % | ID sw | IDF1 % | 3D err (m) | GT | GT tracks | frames |\n'
              '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|')
    lines = [header]
    for result in list(results) + ([total] if total is not None else []):
        error = result.mean_position_error
        lines.append(f'| {result.name} | {_percent(result.motp)} | {_percent(result.mota)} | '
                     f'{_percent(result.false_positive_rate)} | {_percent(result.miss_rate)} | '
                     f'{result.num_switches} | '
                     f'{_percent(result.idf1)} | {"-" if math.isnan(error) else f"{error:.3f}"} | {result.num_gt} | '
                     f'{result.num_gt_tracks} | {result.num_frames} |')
    return '\n'.join(lines)


@dataclass
class Sequence:
    name: str
    gt_path: Path
    tracks_path: Path
    frames_path: Path = None
    images_bag: Path = None


def _parse_args(argv):
    parser = argparse.ArgumentParser(
        prog='evaluate_tracks', description='CLEAR MOT (MOTP, MOTA, FP, FN, ID switches), IDF1 and 3D error '
        'of tracks against ground truth, printed as a Table-3-style markdown table.')
    parser.add_argument('files', nargs='*', metavar='GT TRACKS',
                        help='NAME.gt.txt and NAME.tracks.txt (or a bag recorded from the tracker)')
    parser.add_argument('--pair', nargs=2, action='append', default=[], metavar=('GT', 'TRACKS'),
                        help='one more sequence (repeat for a multi-sequence table with a total row)')
    parser.add_argument('--name', action='append', default=[],
                        help='sequence names, in order (default: NAME of NAME.gt.txt)')
    parser.add_argument('--frames', action='append', default=[], metavar='FRAMES',
                        help='NAME.frames.txt per sequence, in order (default: beside NAME.gt.txt, if there)')
    parser.add_argument('--images', action='append', default=[], metavar='BAG',
                        help='scenario bag per sequence, in order, for a contact sheet of annotated frames')
    parser.add_argument('--out', type=Path, help='folder for the pictures and metrics.json')
    parser.add_argument('--min-visibility', type=float, default=clear_mot.DEFAULT_MIN_VISIBILITY,
                        help='ground truth less visible than this is "don\'t care" (default %(default)s)')
    parser.add_argument('--iou-threshold', type=float, default=clear_mot.DEFAULT_IOU_THRESHOLD,
                        help='box IoU a match needs (default %(default)s)')
    parser.add_argument('--tracks-topic', default=DEFAULT_TRACKS_TOPIC,
                        help='TrackArray topic when TRACKS is a bag (default %(default)s)')
    parser.add_argument('--include-new', action='store_true',
                        help='with a bag, also count unconfirmed (state NEW) tracks')
    parser.add_argument('--contact-frames', type=int, default=12, help='frames on the contact sheet (default 12)')
    args = parser.parse_args(argv)
    if len(args.files) not in (0, 2):
        parser.error('give GT and TRACKS as two arguments, or use --pair GT TRACKS')
    pairs = ([tuple(args.files)] if args.files else []) + [tuple(p) for p in args.pair]
    if not pairs:
        parser.error('nothing to evaluate: give GT TRACKS or --pair GT TRACKS')
    for option in ('name', 'frames', 'images'):
        if len(getattr(args, option)) > len(pairs):
            parser.error(f'more --{option} values ({len(getattr(args, option))}) than sequences ({len(pairs)})')
    if not 0.0 < args.iou_threshold <= 1.0:
        parser.error('--iou-threshold must be in (0, 1]')
    sequences = []
    for i, (gt_path, tracks_path) in enumerate(pairs):
        frames_path = Path(args.frames[i]) if i < len(args.frames) else frames_path_beside(gt_path)
        sequences.append(Sequence(
            name=args.name[i] if i < len(args.name) else sequence_name(gt_path),
            gt_path=Path(gt_path), tracks_path=Path(tracks_path),
            frames_path=frames_path if (i < len(args.frames) or frames_path.is_file()) else None,
            images_bag=Path(args.images[i]) if i < len(args.images) else None))
    names = [s.name for s in sequences]
    if len(set(names)) != len(names):
        parser.error(f'sequence names must differ (got {names}); use --name')
    return args, sequences


def _load_tracks(sequence, args):
    if sequence.tracks_path.suffix != '.bag':
        return mot_files.read_tracks(sequence.tracks_path)
    if sequence.frames_path is None:
        raise FileNotFoundError(f'{sequence.tracks_path} is a bag: mapping it to frames needs '
                                f'{frames_path_beside(sequence.gt_path)} or --frames FRAMES')
    conversion = tracks_from_bag(sequence.tracks_path, sequence.frames_path, topic=args.tracks_topic,
                                 include_new=args.include_new)
    print(f'{sequence.name}: {sequence.tracks_path}: {conversion.summary()}', file=sys.stderr)
    if args.out is not None:
        mot_files.write_mot_file(args.out / f'{sequence.name}.tracks.txt', conversion.rows)
    return conversion.rows


def evaluate_files(gt_path, tracks_path, name=None, frames_path=None,
                   min_visibility=clear_mot.DEFAULT_MIN_VISIBILITY, iou_threshold=clear_mot.DEFAULT_IOU_THRESHOLD):
    """evaluate_sequence on a NAME.gt.txt and a NAME.tracks.txt (frames file: for the frame count)."""
    frames = mot_files.read_frames_file(frames_path) if frames_path else None
    return clear_mot.evaluate_sequence(
        mot_files.read_ground_truth(gt_path), mot_files.read_tracks(tracks_path),
        name=name or sequence_name(gt_path), iou_threshold=iou_threshold, min_visibility=min_visibility,
        frames=[f.frame for f in frames] if frames else None)


def _write_pictures(sequence, ground_truth, tracks, result, args):
    from . import plots
    written = [args.out / f'{sequence.name}_trajectories.png', args.out / f'{sequence.name}_errors.png']
    plots.save_trajectories(written[0], ground_truth, tracks, result, title=sequence.name)
    plots.save_frame_errors(written[1], result, title=sequence.name)
    if sequence.images_bag is not None:
        frames = plots.choose_contact_frames(result, args.contact_frames)
        source = BagImageSource(sequence.images_bag, sequence.frames_path)
        source.preload(frames)
        written.append(args.out / f'{sequence.name}_frames.png')
        plots.save_contact_sheet(written[-1], frames, source, ground_truth, tracks, result,
                                 min_visibility=args.min_visibility, title=sequence.name)
    return written


def main(argv=None):
    args, sequences = _parse_args(argv)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
    results, pictures = [], []
    try:
        for sequence in sequences:
            ground_truth = mot_files.read_ground_truth(sequence.gt_path)
            tracks = _load_tracks(sequence, args)
            frames = mot_files.read_frames_file(sequence.frames_path) if sequence.frames_path else None
            result = clear_mot.evaluate_sequence(
                ground_truth, tracks, name=sequence.name, iou_threshold=args.iou_threshold,
                min_visibility=args.min_visibility, frames=[f.frame for f in frames] if frames else None)
            results.append(result)
            if args.out is not None:
                pictures += _write_pictures(sequence, ground_truth, tracks, result, args)
    except (OSError, ValueError) as err:  # MotFileError is a ValueError naming file and line
        print(f'evaluate_tracks: error: {err}', file=sys.stderr)
        return 2
    total = clear_mot.sum_results(results) if len(results) > 1 else None
    print(format_table(results, total))
    if args.out is not None:
        report = {
            'parameters': {'iou_threshold': args.iou_threshold, 'min_visibility': args.min_visibility},
            'sequences': [dict(result.to_dict(), gt=str(s.gt_path), tracks=str(s.tracks_path),
                               per_frame=_per_frame(result)) for s, result in zip(sequences, results)],
            'total': (total or results[0]).to_dict(),
        }
        (args.out / 'metrics.json').write_text(json.dumps(report, indent=1) + '\n', encoding='utf-8')
        print(f'\nwrote {args.out / "metrics.json"} and {", ".join(p.name for p in pictures)}', file=sys.stderr)
    return 0


def _per_frame(result):
    """Per-frame counts as columns (compact in JSON)."""
    names = ('frame', 'num_gt', 'num_matches', 'num_false_positives', 'num_misses', 'num_switches')
    columns = {name: [getattr(f, name) for f in result.frames] for name in names}
    columns['mean_position_error'] = [None if math.isnan(f.mean_position_error) else f.mean_position_error
                                      for f in result.frames]
    return columns


if __name__ == '__main__':
    sys.exit(main())
