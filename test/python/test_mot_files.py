"""NAME.gt.txt / NAME.tracks.txt / NAME.frames.txt reading and writing."""
import pytest

from rgbd_people_tracking_tooling.harness.mot_files import (
    FrameStamp, MotFileError, MotRow, read_frames_file, read_ground_truth, read_tracks, write_frames_file,
    write_mot_file)

GOOD_LINES = [
    '# frame,id,bb_left,bb_top,bb_width,bb_height,visibility,x,y,z',
    '1,3,100.5,50,40,120,0.9,1.25,-0.5,0',
    '',
    '1,4,300,60,38.25,110,1,2.0,0.75,0.0',
    '2,3,102,50,40,120,0.0,1.3,-0.5,0',
]


def write_lines(path, lines):
    path.write_text('\n'.join(lines) + '\n')
    return path


def test_reads_rows_skipping_comments_and_blank_lines(tmp_path):
    rows = read_ground_truth(write_lines(tmp_path / 'a.gt.txt', GOOD_LINES))
    assert rows[0] == MotRow(1, 3, 100.5, 50.0, 40.0, 120.0, 0.9, 1.25, -0.5, 0.0)
    assert [(r.frame, r.id) for r in rows] == [(1, 3), (1, 4), (2, 3)]
    assert rows[1].box == (300.0, 60.0, 38.25, 110.0) and rows[1].position == (2.0, 0.75, 0.0)


def test_write_then_read_is_exact(tmp_path):
    rows = [MotRow(2, 1, 1 / 3, 2.5, 40.0, 99.999999, 0.123456789, -1e-7, 3.25, 0.0),
            MotRow(1, 7, 0.0, 0.0, 1.0, 1.0, -2.5, 0.0, 0.0, 0.0)]
    path = tmp_path / 'a.tracks.txt'
    write_mot_file(path, rows)
    assert read_tracks(path) == sorted(rows, key=lambda r: (r.frame, r.id))
    assert path.read_text().splitlines()[0].startswith('1,7,0.0,0.0,1.0,1.0,-2.5,')


@pytest.mark.parametrize('bad_line, complaint', [
    ('1,3,100,50,40,120,0.9,1.25,-0.5', 'expected 10 comma-separated columns'),
    ('1,3,100,50,40,120,0.9,1.25,-0.5,0,7', 'found 11'),
    ('x,3,100,50,40,120,0.9,1.25,-0.5,0', 'frame is not a number'),
    ('0,3,100,50,40,120,0.9,1.25,-0.5,0', 'frame must be >= 1'),
    ('1.5,3,100,50,40,120,0.9,1.25,-0.5,0', 'frame is not an integer'),
    ('1,-1,100,50,40,120,0.9,1.25,-0.5,0', 'id must be >= 0'),
    ('1,3,abc,50,40,120,0.9,1.25,-0.5,0', 'bb_left is not a number'),
    ('1,3,100,50,0,120,0.9,1.25,-0.5,0', 'width and height must be positive'),
    ('1,3,100,50,40,-5,0.9,1.25,-0.5,0', 'width and height must be positive'),
    ('1,3,100,50,40,120,1.5,1.25,-0.5,0', 'visibility must be in [0, 1]'),
    ('1,3,100,50,40,120,0.9,nan,-0.5,0', 'x is not finite'),
    ('1,3,100,50,40,120,0.9,1.25,-0.5,inf', 'z is not finite'),
    ('1,4,300,60,38,110,1,2,0.75,0', 'id 4 appears twice in frame 1 (first on line 4)'),
])
def test_malformed_line_error_names_file_line_and_problem(tmp_path, bad_line, complaint):
    path = write_lines(tmp_path / 'scene.gt.txt', GOOD_LINES + [bad_line])
    with pytest.raises(MotFileError) as caught:
        read_ground_truth(path)
    message = str(caught.value)
    assert message.startswith(f'{path}, line 6: ')
    assert complaint in message
    assert caught.value.line_number == 6 and caught.value.path == str(path)
    assert isinstance(caught.value, ValueError)


def test_tracks_file_visibility_column_is_a_confidence(tmp_path):
    rows = read_tracks(write_lines(tmp_path / 'a.tracks.txt', ['5,2,10,10,20,40,-1.75,0,0,0']))
    assert rows[0].visibility == -1.75
    with pytest.raises(MotFileError, match='visibility'):
        read_ground_truth(tmp_path / 'a.tracks.txt')


def test_integral_float_ids_are_accepted(tmp_path):
    rows = read_tracks(write_lines(tmp_path / 'a.tracks.txt', ['5.0,2.000,10,10,20,40,1,0,0,0']))
    assert (rows[0].frame, rows[0].id) == (5, 2)


def test_binary_garbage_names_the_line(tmp_path):
    path = tmp_path / 'a.gt.txt'
    path.write_bytes(b'1,3,100,50,40,120,0.9,1.25,-0.5,0\n\xff\xfe\x00\n')
    with pytest.raises(MotFileError, match='line 2: not UTF-8'):
        read_ground_truth(path)


def test_frames_file_round_trip_with_exact_nanoseconds(tmp_path):
    stamps = [FrameStamp(1, 'camera', 1_700_000_000_033_333_333), FrameStamp(2, 'left', 5)]
    path = tmp_path / 'a.frames.txt'
    write_frames_file(path, stamps)
    assert path.read_text().splitlines() == ['frame,sensor_namespace,stamp', '1,camera,1700000000.033333333',
                                             '2,left,0.000000005']
    assert read_frames_file(path) == stamps


def test_frames_file_without_header_or_with_other_column_names(tmp_path):
    plain = write_lines(tmp_path / 'p.frames.txt', ['1,/camera/,12.5', '2,camera,12.533'])
    assert read_frames_file(plain) == [FrameStamp(1, 'camera', 12_500_000_000),
                                       FrameStamp(2, 'camera', 12_533_000_000)]
    renamed = write_lines(tmp_path / 'r.frames.txt', ['stamp_ns,frame,namespace', '42,3,cam_b'])
    assert read_frames_file(renamed) == [FrameStamp(3, 'cam_b', 42)]


@pytest.mark.parametrize('lines, line_number, complaint', [
    (['frame,sensor_namespace', '1,camera'], 1, 'lacks one of the columns'),
    (['1,camera,1.5', '1,camera,1.6'], 2, 'frame 1 appears twice (first on line 1)'),
    (['frame,sensor_namespace,stamp', '1,camera,-1.5'], 2, 'stamp is not non-negative decimal seconds'),
    (['1,camera,1.0123456789'], 1, 'at most 9 decimals'),
    (['1,camera,0.5', '2,camera'], 2, 'expected 3 comma-separated columns'),
    (['0,camera,1.0'], 1, 'frame must be >= 1'),
])
def test_malformed_frames_file_names_the_line(tmp_path, lines, line_number, complaint):
    path = write_lines(tmp_path / 'bad.frames.txt', lines)
    with pytest.raises(MotFileError) as caught:
        read_frames_file(path)
    assert str(path) in str(caught.value) and complaint in str(caught.value)
    assert caught.value.line_number == line_number
