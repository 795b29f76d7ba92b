"""Read and write the harness's MOTChallenge-style text files.

Both the ground truth (`NAME.gt.txt`) and the tracker output (`NAME.tracks.txt`) hold one line per
person per RGB frame, comma separated:

    frame,id,bb_left,bb_top,bb_width,bb_height,visibility,x,y,z

`frame` is the 1-based index of the RGB image in the bag, `id` a non-negative integer identity, the
box is in RGB pixels, and x,y,z is the person's floor point in the fixed frame (metres). In ground
truth the visibility column is the visible fraction of the person, in [0, 1]; in tracker output it
holds the track's detection confidence (any finite number). Blank lines and lines starting with `#`
are skipped. A frame may not hold the same id twice.
"""
import math
from dataclasses import dataclass

from ..atomic_files import atomic_output

COLUMNS = ('frame', 'id', 'bb_left', 'bb_top', 'bb_width', 'bb_height', 'visibility', 'x', 'y', 'z')


class MotFileError(ValueError):
    """A malformed line in a ground-truth or tracks file; the message names the file and line."""

    def __init__(self, path, line_number, problem):
        self.path = str(path)
        self.line_number = line_number
        self.problem = problem
        super().__init__(f'{self.path}, line {line_number}: {problem}')


@dataclass(frozen=True)
class MotRow:
    """One person in one frame: a ground-truth annotation or a track's output."""
    frame: int
    id: int
    bb_left: float
    bb_top: float
    bb_width: float
    bb_height: float
    visibility: float
    x: float
    y: float
    z: float

    @property
    def box(self):
        """(left, top, width, height) in pixels."""
        return (self.bb_left, self.bb_top, self.bb_width, self.bb_height)

    @property
    def position(self):
        """(x, y, z) floor point in the fixed frame, metres."""
        return (self.x, self.y, self.z)


def _parse_integer(text, column):
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f'{column} is not a number: {text!r}') from None
    if not math.isfinite(value) or value != int(value):
        raise ValueError(f'{column} is not an integer: {text!r}')
    return int(value)


def _parse_finite(text, column):
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f'{column} is not a number: {text!r}') from None
    if not math.isfinite(value):
        raise ValueError(f'{column} is not finite: {text!r}')
    return value


def parse_line(text, is_ground_truth=True):
    """One line's fields as a MotRow; raises ValueError saying which column is wrong."""
    fields = [field.strip() for field in text.split(',')]
    if len(fields) != len(COLUMNS):
        raise ValueError(f'expected {len(COLUMNS)} comma-separated columns '
                         f'({",".join(COLUMNS)}), found {len(fields)}')
    frame = _parse_integer(fields[0], 'frame')
    if frame < 1:
        raise ValueError(f'frame must be >= 1 (1-based image index), found {frame}')
    track_id = _parse_integer(fields[1], 'id')
    if track_id < 0:
        raise ValueError(f'id must be >= 0, found {track_id}')
    numbers = [_parse_finite(value, column) for value, column in zip(fields[2:], COLUMNS[2:])]
    left, top, width, height, visibility, x, y, z = numbers
    if width <= 0 or height <= 0:
        raise ValueError(f'box width and height must be positive, found {width:g} x {height:g}')
    if is_ground_truth and not 0.0 <= visibility <= 1.0:
        raise ValueError(f'visibility must be in [0, 1], found {visibility:g}')
    return MotRow(frame, track_id, left, top, width, height, visibility, x, y, z)


def parse_lines(lines, source, is_ground_truth=True):
    """Rows of an iterable of text lines; errors name `source` and the 1-based line number."""
    rows = []
    first_line_of = {}
    for line_number, line in enumerate(lines, start=1):
        text = line.strip()
        if not text or text.startswith('#'):
            continue
        try:
            row = parse_line(text, is_ground_truth)
        except ValueError as err:
            raise MotFileError(source, line_number, str(err)) from None
        key = (row.frame, row.id)
        if key in first_line_of:
            raise MotFileError(source, line_number,
                               f'id {row.id} appears twice in frame {row.frame} '
                               f'(first on line {first_line_of[key]})')
        first_line_of[key] = line_number
        rows.append(row)
    return rows


def _decoded_lines(stream, path):
    for line_number, raw in enumerate(stream, start=1):
        try:
            yield raw.decode('utf-8')
        except UnicodeDecodeError:
            raise MotFileError(path, line_number, 'not UTF-8 text') from None


def read_mot_file(path, is_ground_truth=True):
    """All rows of a NAME.gt.txt (is_ground_truth) or NAME.tracks.txt file, in file order."""
    with open(path, 'rb') as stream:
        return parse_lines(_decoded_lines(stream, path), path, is_ground_truth)


def read_ground_truth(path):
    """Rows of a NAME.gt.txt file (visibility checked to lie in [0, 1])."""
    return read_mot_file(path, is_ground_truth=True)


def read_tracks(path):
    """Rows of a NAME.tracks.txt file (the visibility column holds a confidence)."""
    return read_mot_file(path, is_ground_truth=False)


def format_row(row):
    """The file line of a row (no newline); floats are written exactly (shortest round-trip form)."""
    numbers = (row.bb_left, row.bb_top, row.bb_width, row.bb_height, row.visibility,
               row.x, row.y, row.z)
    return ','.join([str(int(row.frame)), str(int(row.id))] + [repr(float(v)) for v in numbers])


def write_mot_file(path, rows):
    """Write rows sorted by (frame, id), one line each (atomically, never through a symbolic link:
    atomic_files.atomic_output)."""
    ordered = sorted(rows, key=lambda row: (row.frame, row.id))
    with atomic_output(path) as stream:
        for row in ordered:
            stream.write(format_row(row) + '\n')


def rows_by_frame(rows):
    """{frame: [rows of that frame]}."""
    frames = {}
    for row in rows:
        frames.setdefault(row.frame, []).append(row)
    return frames


# NAME.frames.txt: which sensor image and stamp each 1-based frame index stands for. The renderer
# writes it beside NAME.gt.txt; its columns are `frame,sensor_namespace,stamp` with the stamp in
# decimal seconds. A first line of column names (any order) is allowed; recognised names are
# frame; sensor_namespace / namespace; stamp / stamp_sec (decimal seconds) or stamp_ns (integer ns).
_FRAME_COLUMN_ALIASES = {
    'frame': 'frame',
    'sensor_namespace': 'namespace', 'namespace': 'namespace', 'sensor': 'namespace',
    'stamp': 'stamp_sec', 'stamp_sec': 'stamp_sec', 'stamp_ns': 'stamp_ns',
}


@dataclass(frozen=True)
class FrameStamp:
    """Frame index -> the sensor namespace (no slashes) and stamp (ns) of that RGB image."""
    frame: int
    namespace: str
    stamp_ns: int


def _seconds_to_ns(text):
    """Decimal seconds to integer nanoseconds without float rounding."""
    whole, _, fraction = text.partition('.')
    if not whole.isdigit() or (fraction and not fraction.isdigit()) or len(fraction) > 9:
        raise ValueError(f'stamp is not non-negative decimal seconds with at most 9 decimals: {text!r}')
    return int(whole) * 1_000_000_000 + int(fraction.ljust(9, '0') if fraction else 0)


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_frames_file(path):
    """FrameStamps of a NAME.frames.txt file, in file order; errors name the file and line."""
    columns = {'frame': 0, 'namespace': 1, 'stamp_sec': 2}
    stamps, line_of_frame = [], {}
    with open(path, 'rb') as stream:
        for line_number, line in enumerate(_decoded_lines(stream, path), start=1):
            fields = [field.strip() for field in line.strip().split(',')]
            header_comment = not stamps and fields[0].startswith('#')
            if header_comment:  # the renderer writes its header as `# frame,sensor,optical_frame,stamp`
                fields[0] = fields[0].lstrip('#').strip()
            if fields == [''] or (fields[0].startswith('#') and not header_comment):
                continue
            if not stamps and not _is_number(fields[0]):
                names = [_FRAME_COLUMN_ALIASES.get(name.lower()) for name in fields]
                columns = {name: index for index, name in enumerate(names) if name}
                if 'frame' not in columns or 'namespace' not in columns or \
                        not ('stamp_sec' in columns or 'stamp_ns' in columns):
                    raise MotFileError(path, line_number, f'header {line.strip()!r} lacks one of the columns '
                                       'frame, sensor_namespace, stamp (or stamp_ns)')
                continue
            try:
                if len(fields) <= max(columns.values()):
                    raise ValueError(f'expected {max(columns.values()) + 1} comma-separated columns '
                                     f'(frame,sensor_namespace,stamp), found {len(fields)}')
                frame = _parse_integer(fields[columns['frame']], 'frame')
                if frame < 1:
                    raise ValueError(f'frame must be >= 1, found {frame}')
                namespace = fields[columns['namespace']].strip('/')
                if 'stamp_ns' in columns:
                    stamp_ns = _parse_integer(fields[columns['stamp_ns']], 'stamp_ns')
                    if stamp_ns < 0:
                        raise ValueError(f'stamp_ns must be >= 0, found {stamp_ns}')
                else:
                    stamp_ns = _seconds_to_ns(fields[columns['stamp_sec']])
            except ValueError as err:
                raise MotFileError(path, line_number, str(err)) from None
            if frame in line_of_frame:
                raise MotFileError(path, line_number,
                                   f'frame {frame} appears twice (first on line {line_of_frame[frame]})')
            line_of_frame[frame] = line_number
            stamps.append(FrameStamp(frame, namespace, stamp_ns))
    return stamps


def write_frames_file(path, stamps):
    """Write FrameStamps as `frame,sensor_namespace,stamp` (decimal seconds), with that header
    (atomically, as write_mot_file)."""
    with atomic_output(path) as stream:
        stream.write('frame,sensor_namespace,stamp\n')
        for stamp in sorted(stamps, key=lambda s: s.frame):
            seconds, nanoseconds = divmod(int(stamp.stamp_ns), 1_000_000_000)
            stream.write(f'{stamp.frame},{stamp.namespace},{seconds}.{nanoseconds:09d}\n')
